// SPDX-License-Identifier: MIT
#include "render/embree/embree_handles.h"

#include <cstring>

#include "core/common/errors.h"

namespace ecvgrasp::internal {

const char* EmbreeErrorName(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE:
      return "no error";
    case RTC_ERROR_UNKNOWN:
      return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
      return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
      return "cancelled";
  }
  return "unrecognised error code";
}

EmbreeDevice::EmbreeDevice(const std::string& config) {
  device_ = rtcNewDevice(config.empty() ? nullptr : config.c_str());
  if (device_ == nullptr) {
    throw WorkError(std::string("Embree: rtcNewDevice(\"") + config +
                    "\") failed: " + EmbreeErrorName(rtcGetDeviceError(nullptr)));
  }
  rtcSetDeviceErrorFunction(device_, &EmbreeDevice::OnError, this);
}

EmbreeDevice::~EmbreeDevice() {
  if (device_ != nullptr) rtcReleaseDevice(device_);
}

void EmbreeDevice::OnError(void* user, RTCError code, const char* message) {
  // Called from inside Embree, possibly on a worker thread: never throw here, only record.
  auto* self = static_cast<EmbreeDevice*>(user);
  std::lock_guard<std::mutex> lock(self->mutex_);
  self->last_message_ = std::string(EmbreeErrorName(code)) + ": " + (message ? message : "");
}

void EmbreeDevice::Check(const std::string& context) {
  const RTCError code = rtcGetDeviceError(device_);
  std::string message;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    message.swap(last_message_);
  }
  if (code == RTC_ERROR_NONE && message.empty()) return;
  if (message.empty()) message = EmbreeErrorName(code);
  throw WorkError("Embree: " + context + ": " + message);
}

EmbreeScene::EmbreeScene(EmbreeDevice& device) : device_(device) {
  scene_ = rtcNewScene(device_.get());
  device_.Check("rtcNewScene");
  // Camera images are traced once per frame: a high-quality BVH pays off over millions of rays.
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  device_.Check("rtcSetSceneFlags");
}

EmbreeScene::~EmbreeScene() {
  if (scene_ != nullptr) rtcReleaseScene(scene_);
}

unsigned EmbreeScene::AddTriangles(const float* xyz, size_t vertex_count, const unsigned* indices,
                                   size_t triangle_count) {
  RTCGeometry geometry = rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
  device_.Check("rtcNewGeometry(TRIANGLE)");
  // rtcSetNewGeometryBuffer allocates with the padding Embree's SIMD loads need.
  auto* vertex_buffer = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), vertex_count));
  auto* index_buffer = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangle_count));
  if (vertex_buffer == nullptr || index_buffer == nullptr) {
    rtcReleaseGeometry(geometry);
    device_.Check("rtcSetNewGeometryBuffer");
    throw WorkError("Embree: rtcSetNewGeometryBuffer returned no buffer");
  }
  std::memcpy(vertex_buffer, xyz, vertex_count * 3 * sizeof(float));
  std::memcpy(index_buffer, indices, triangle_count * 3 * sizeof(unsigned));
  rtcCommitGeometry(geometry);
  const unsigned id = rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);  // the scene holds its own reference
  device_.Check("rtcAttachGeometry");
  return id;
}

void EmbreeScene::Intersect8(const int* valid, RTCRayHit8& packet) const {
  for (int i = 0; i < 8; ++i) {
    packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    packet.hit.primID[i] = RTC_INVALID_GEOMETRY_ID;
    packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect8(valid, scene_, &context, &packet);
}

void EmbreeScene::Occluded8(const int* valid, RTCRay8& rays) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcOccluded8(valid, scene_, &context, &rays);
}

void EmbreeScene::Commit() {
  rtcCommitScene(scene_);
  device_.Check("rtcCommitScene");
}

}  // namespace ecvgrasp::internal

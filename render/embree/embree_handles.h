// SPDX-License-Identifier: MIT
// Small RAII owners of Embree devices and scenes. Embree reports errors through a callback and
// a per-device error code; these types collect both and turn them into WorkError exceptions
// that say which call failed.
#pragma once

#include <embree3/rtcore.h>

#include <mutex>
#include <string>

namespace ecvgrasp::internal {

class EmbreeDevice {
 public:
  // `config` is Embree's device configuration string (e.g. "threads=2"), may be empty.
  explicit EmbreeDevice(const std::string& config = "");
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;

  RTCDevice get() const { return device_; }
  // Throws WorkError("Embree: <context>: ...") when a call since the last check failed.
  void Check(const std::string& context);

 private:
  static void OnError(void* user, RTCError code, const char* message);

  RTCDevice device_ = nullptr;
  std::mutex mutex_;
  std::string last_message_;  // from the error callback, guarded by mutex_
};

class EmbreeScene {
 public:
  explicit EmbreeScene(EmbreeDevice& device);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  RTCScene get() const { return scene_; }
  // Adds a triangle mesh and returns its geometry id. Vertices are 3 floats each, triangles 3
  // unsigned indices each (validated by the caller).
  unsigned AddTriangles(const float* xyz, size_t vertex_count, const unsigned* indices,
                        size_t triangle_count);
  void Commit();

  // Closest hits of a packet of 8 rays (lanes with valid[i] == -1), traced as coherent rays;
  // the hit fields are reset first, so a miss leaves geomID == RTC_INVALID_GEOMETRY_ID.
  void Intersect8(const int* valid, RTCRayHit8& packet) const;
  // Occlusion of a packet of 8 rays: Embree sets tfar to -inf in the lanes that are blocked.
  void Occluded8(const int* valid, RTCRay8& rays) const;

 private:
  EmbreeDevice& device_;
  RTCScene scene_ = nullptr;
};

// Name of an Embree error code, for messages.
const char* EmbreeErrorName(RTCError code);

}  // namespace ecvgrasp::internal

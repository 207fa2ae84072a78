// SPDX-License-Identifier: MIT
#include "core/sim/frames.h"

#include <fmt/format.h>

#include <cstring>
#include <fstream>
#include <iterator>

#include "core/common/errors.h"
#include "core/io/read_file.h"

namespace ecvgrasp {

namespace {

constexpr char kMagic[] = "ecvgrasp-frames1";
constexpr size_t kMagicSize = 16;
static_assert(sizeof(kMagic) == kMagicSize + 1);

// Explicit little-endian encoding, so files are the same on any host.
void PutU(std::string& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void PutF32(std::string& out, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  PutU(out, u, 4);
}
void PutF64(std::string& out, double d) {
  std::uint64_t u;
  std::memcpy(&u, &d, 8);
  PutU(out, u, 8);
}

class Reader {
 public:
  Reader(const std::string& data, const std::filesystem::path& file) : data_(data), file_(file) {}
  std::uint64_t U(int bytes) {
    Need(bytes);
    std::uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) {
      v |= std::uint64_t(static_cast<unsigned char>(data_[pos_ + i])) << (8 * i);
    }
    pos_ += bytes;
    return v;
  }
  float F32() {
    const std::uint32_t u = static_cast<std::uint32_t>(U(4));
    float f;
    std::memcpy(&f, &u, 4);
    return f;
  }
  double F64() {
    const std::uint64_t u = U(8);
    double d;
    std::memcpy(&d, &u, 8);
    return d;
  }
  std::string Bytes(size_t n) {
    Need(n);
    std::string s = data_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  bool AtEnd() const { return pos_ == data_.size(); }
  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError(file_.string(), fmt::format("byte {}", pos_), what);
  }

 private:
  void Need(size_t n) const {
    if (data_.size() - pos_ < n) Fail("truncated ecvgrasp-frames/1 file");
  }
  const std::string& data_;
  const std::filesystem::path& file_;
  size_t pos_ = 0;
};

}  // namespace

const char* TrialPhaseName(TrialPhase p) {
  switch (p) {
    case TrialPhase::kStart:
      return "start";
    case TrialPhase::kClose:
      return "close";
    case TrialPhase::kLift:
      return "lift";
    case TrialPhase::kHold:
      return "hold";
    case TrialPhase::kEnd:
      return "end";
  }
  return "?";
}

std::string EncodeTrialFrames(const TrialFrames& frames) {
  std::string out(kMagic, kMagicSize);
  PutU(out, frames.body_names.size(), 4);
  PutU(out, static_cast<std::uint64_t>(frames.joint_count), 4);
  PutU(out, frames.frames.size(), 4);
  PutF64(out, frames.frame_rate);
  for (const std::string& name : frames.body_names) {
    PutU(out, name.size(), 2);
    out += name;
  }
  for (const Frame& f : frames.frames) {
    PutF32(out, f.time);
    PutU(out, static_cast<std::uint8_t>(f.phase), 1);
    for (int j = 0; j < frames.joint_count; ++j) {
      PutF32(out, j < static_cast<int>(f.joints.size()) ? f.joints[j] : 0.0f);
    }
    for (size_t b = 0; b < frames.body_names.size(); ++b) {
      const BodyPose p = b < f.poses.size() ? f.poses[b] : BodyPose{};
      for (int k = 0; k < 3; ++k) PutF32(out, p.position[k]);
      for (int k = 0; k < 4; ++k) PutF32(out, p.orientation.coeffs()[k]);  // x y z w
    }
  }
  return out;
}

void WriteTrialFrames(const std::filesystem::path& file, const TrialFrames& frames) {
  const std::string out = EncodeTrialFrames(frames);
  std::ofstream os(file, std::ios::binary);
  os.write(out.data(), static_cast<std::streamsize>(out.size()));
  if (!os) throw WorkError("cannot write " + file.string());
}

TrialFrames ReadTrialFrames(const std::filesystem::path& file) {
  // A 2 s trial is about 20 KB; 256 MB holds hours.
  const std::string data = ReadFileBytes(file, size_t{256} << 20);
  Reader r(data, file);
  if (r.Bytes(kMagicSize) != std::string(kMagic, kMagicSize)) {
    r.Fail("not an ecvgrasp-frames/1 file (bad magic)");
  }
  TrialFrames out;
  const auto bodies = r.U(4);
  const auto joints = r.U(4);
  const auto count = r.U(4);
  out.frame_rate = r.F64();
  // Checked before the cast: 0x82007be read as an int was negative (found by tests/fuzz).
  if (bodies > 4096 || joints > 64) r.Fail("implausible body or joint count");
  out.joint_count = static_cast<int>(joints);
  for (std::uint64_t b = 0; b < bodies; ++b) out.body_names.push_back(r.Bytes(r.U(2)));
  const size_t frame_bytes = 5 + 4 * out.joint_count + 28 * bodies;
  if (count > (data.size() / frame_bytes) + 1) r.Fail("frame count larger than the file");
  out.frames.resize(count);
  for (Frame& f : out.frames) {
    f.time = r.F32();
    const auto phase = r.U(1);
    if (phase > static_cast<std::uint64_t>(TrialPhase::kEnd)) r.Fail("unknown trial phase");
    f.phase = static_cast<TrialPhase>(phase);
    f.joints.resize(out.joint_count);
    for (float& j : f.joints) j = r.F32();
    f.poses.resize(bodies);
    for (BodyPose& p : f.poses) {
      for (int k = 0; k < 3; ++k) p.position[k] = r.F32();
      for (int k = 0; k < 4; ++k) p.orientation.coeffs()[k] = r.F32();
    }
  }
  if (!r.AtEnd()) r.Fail("trailing bytes after the last frame");
  return out;
}

}  // namespace ecvgrasp

// SPDX-License-Identifier: MIT
// Fuzz targets: one per reader of outside files. Each body is a plain function taking the
// file's bytes, so the same code runs under libFuzzer (-DECVGRASP_FUZZ=ON, fuzz_main.cpp) and
// as a seeded GoogleTest loop in the normal build (fuzz_loop_test.cpp).
//
// The contract every target checks: the reader either succeeds or throws InputError or
// WorkError (core/common/errors.h). Any other exception escapes the body (libFuzzer reports it
// as a crash through std::terminate, the test loop as a failure); a crash, hang, abort or
// sanitizer report is a failure by itself.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace ecvgrasp::fuzz {

struct FuzzTarget {
  const char* name;                               // "scene", "mesh", ...
  void (*run)(const uint8_t* data, size_t size);  // the body
  std::vector<std::string> (*seeds)();            // the seed corpus (file bytes)
  const char* dict;                               // tests/fuzz/<dict>: the format's keys
};

// Every target, in a fixed order.
const std::vector<FuzzTarget>& Targets();
const FuzzTarget* FindTarget(const std::string& name);

// A scene file (ecvgrasp-scene/1), loaded with LoadScene from a scratch folder that sees the
// repository's object models (scenes/objects, tests/data/malformed/objects), and the same
// bytes as an object model file (LoadObjectModel) beside those models' meshes and textures.
void FuzzScene(const uint8_t* data, size_t size);
// A mesh file through LoadMeshFile (assimp); the extension follows the content (ply, off, glb,
// gltf, stl, obj).
void FuzzMesh(const uint8_t* data, size_t size);
// calib.yml (OpenCV FileStorage) or Middlebury calib.txt through ReadCalibration.
void FuzzCalibration(const uint8_t* data, size_t size);
// Image bytes through ReadImageHeader + DecodeImage (colour and unchanged), DecodeTextureImage
// and, for TIFF bytes, ReadFloatTiff.
void FuzzImage(const uint8_t* data, size_t size);
// grasps.json through ReadGraspFile.
void FuzzGraspFile(const uint8_t* data, size_t size);
// A trial's .frames file through ReadTrialFrames.
void FuzzTrialFrames(const uint8_t* data, size_t size);

// The folder the targets write their input files into (created once per process).
std::filesystem::path FuzzWorkDir();

}  // namespace ecvgrasp::fuzz

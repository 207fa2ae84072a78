// SPDX-License-Identifier: MIT
// A small seeded mutator for the GoogleTest fuzz loops (what libFuzzer does with coverage
// feedback, done blindly with a fixed seed so CI runs the targets without clang): bit flips,
// byte overwrites, truncation, span deletion and duplication, insertion of the format's
// dictionary tokens, decimal numbers replaced by extreme values and binary integers by extreme
// 32-bit patterns.
#pragma once

#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

namespace ecvgrasp::fuzz {

// Tokens of a libFuzzer dictionary file (`"token"` or `name="token"` per line, `#` comments,
// \\, \" and \xNN escapes). Throws std::runtime_error when the file cannot be read.
std::vector<std::string> ReadDictionary(const std::filesystem::path& file);

class Mutator {
 public:
  Mutator(uint32_t seed, std::vector<std::string> dictionary);
  // `input` with 1 to 4 random mutations applied.
  std::string Mutate(const std::string& input);

 private:
  size_t Below(size_t n);  // uniform in [0, n), 0 for n == 0
  void MutateOnce(std::string& s);

  std::mt19937 rng_;
  std::vector<std::string> dictionary_;
};

}  // namespace ecvgrasp::fuzz

// SPDX-License-Identifier: MIT
// Paths tests rely on: the source tree (scene library, test data) and a scratch folder; running
// the built binary and reading what it wrote.
#pragma once

#include <filesystem>
#include <string>

namespace ecvgrasp::testing {

std::filesystem::path SourceDir();       // the repository root
std::filesystem::path ScenesDir();       // <root>/scenes
std::filesystem::path EcvgraspBinary();  // the built `ecvgrasp` executable
// A fresh empty folder for the running test (under the build tree's Testing/scratch), named
// after the test; kept after the run so failures can be inspected.
std::filesystem::path ScratchDir();

struct CommandResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};
// Runs `ecvgrasp <args>` (args are shell-quoted by the caller) and captures its output.
CommandResult RunEcvgrasp(const std::string& args);

// `p` in single quotes for a shell command line (test paths hold no single quote).
std::string Quote(const std::filesystem::path& p);
// A file's bytes; "" when it cannot be read.
std::string Slurp(const std::filesystem::path& p);

}  // namespace ecvgrasp::testing

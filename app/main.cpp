// SPDX-License-Identifier: MIT
#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  CLI::App app{"ecvgrasp: grasping unknown objects from stereo with an Early Cognitive Vision system"};
  app.require_subcommand(1);
  CLI11_PARSE(app, argc, argv);
  return 0;
}

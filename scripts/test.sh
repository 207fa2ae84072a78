#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Fresh Debian 12 machine to a full test run: installs the packages, builds, checks
# formatting and runs every test (unit, end-to-end CLI, headless-browser) through CTest.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$here/build}"
"$here/scripts/install-deps.sh"
"$here/scripts/check-format.sh"
"$here/scripts/build.sh"
cd "$build"
ctest --output-on-failure --timeout 900 -j "$(nproc)"

#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Fresh Debian 12 machine to a demo report: installs the packages, builds, runs
# `ecvgrasp demo --out out/demo` and prints the path of its index.html.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/install-deps.sh"
"$here/scripts/build.sh"
"${BUILD_DIR:-$here/build}/app/ecvgrasp" demo --out "${DEMO_OUT:-$here/out/demo}"

#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs every Debian package the build, the tests and the demo need. Idempotent and
# non-interactive; run as root or through sudo on Debian 12.
set -euo pipefail

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive

PACKAGES=(
  build-essential cmake ninja-build pkg-config clang-format clang-tidy
  libeigen3-dev libopencv-dev libbullet-dev libosmesa6-dev libassimp-dev assimp-testmodels
  libembree-dev libtbb-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev
  libkainjow-mustache-dev libgtest-dev libgmock-dev libbenchmark-dev libpng-dev libtiff-dev
  libgoogle-perftools-dev
  chromium parallel
)
# Node.js for the browser test; a machine may already carry a Node.js with its own npm.
command -v npm >/dev/null 2>&1 || PACKAGES+=(nodejs npm)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Browser test driver (playwright-core drives the Debian chromium; it downloads no browser).
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ ! -d "$here/tests/browser/node_modules/playwright-core" ]; then
  (cd "$here/tests/browser" && npm install --no-audit --no-fund --silent)
fi

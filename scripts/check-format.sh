#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Fails when project C++ files are not clang-formatted (.clang-format at the top level).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
mapfile -t files < <(git ls-files -- 'app/*.cpp' 'app/*.h' 'core/*.cpp' 'core/*.h' 'render/*.cpp' \
  'render/*.h' 'tests/*.cpp' 'tests/*.h' 'bench/*.cpp')
[ "${#files[@]}" -eq 0 ] && exit 0
clang-format --dry-run --Werror "${files[@]}"

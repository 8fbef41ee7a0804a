#!/usr/bin/env bash
# The whole test suite from a clean clone: install what is missing, build, run CTest.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CBOSTM_BUILD_DIR:-$root/build}"
bash "$root/tools/install-deps.sh"
CBOSTM_BUILD_DIR="$build" bash "$root/tools/build.sh"
ctest --test-dir "$build" --output-on-failure -j "$(nproc)"

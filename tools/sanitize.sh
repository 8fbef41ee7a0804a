#!/usr/bin/env bash
# The whole test suite under AddressSanitizer and UndefinedBehaviorSanitizer, to run before a
# release: configures build-asan/ (RelWithDebInfo, -fsanitize=address,undefined), builds, and runs
# ctest; any finding stops its test, which then fails. Extra arguments go to ctest (e.g. -R patrol).
# Results of the last run: docs/hardening.md.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CBOSTM_ASAN_BUILD_DIR:-$root/build-asan}"
jobs="${CBOSTM_JOBS:-$(nproc)}"
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCBOSTM_SANITIZE=address,undefined \
  -DCBOSTM_BUILD_BENCHMARKS=OFF "${launcher[@]}" >/dev/null
cmake --build "$build" -j "$jobs"

# detect_leaks: leaks count as findings. The CLI tests run cboscan as a child; it inherits these.
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
# Memory third-party libraries hold until exit by design (fontconfig's caches): see the file.
export LSAN_OPTIONS="suppressions=$root/tools/lsan-suppressions.txt:print_suppressions=0"
start=$(date +%s)
status=0
ctest --test-dir "$build" --output-on-failure --timeout 1800 "$@" || status=$?
echo "sanitize: ctest exit status $status after $(( $(date +%s) - start )) s (build: $build)"
exit "$status"

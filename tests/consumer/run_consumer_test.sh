#!/usr/bin/env bash
# Installs the built cbostm into a scratch prefix, then builds and runs a project that only knows
# find_package(cbostm): proves the exported package works from the install tree alone, and that a
# program linking the classifying components loads no SQLite, libtorch or simulator.
#   run_consumer_test.sh BUILD_DIR EXAMPLE_DIR SITE TEMPLATES FRAME
set -euo pipefail
build_dir="$1"
source_dir="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
cmake -S "$source_dir" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/build" >/dev/null
libs="$(ldd "$work/build/consumer")"
if grep -E 'sqlite|torch|cbostm_(map|eval|synth|peers)' <<<"$libs"; then
  echo "consumer: links more than the classifying components (above)" >&2
  exit 1
fi
echo "consumer: loads $(grep -c 'libcbostm_' <<<"$libs") cbostm libraries, no SQLite, libtorch or simulator"
if [ ! -f "$5" ]; then
  echo "consumer: $5 not present, frame not inspected"
  exit 0
fi
"$work/build/consumer" "$3" "$4" "$5"

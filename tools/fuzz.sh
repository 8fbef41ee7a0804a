#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) into build-fuzz/ and runs each in turn, one
# process at a time, for a bounded number of executions or seconds (whichever comes first).
#
#   tools/fuzz.sh [TARGET...]   targets: pcd ply png tiff pgm site template predictions bag bag_messages
#                               (default: all; the bag ones need ROS)
#   FUZZ_RUNS=10000000 FUZZ_SECONDS=3600 tools/fuzz.sh pcd
#
# New inputs go to build-fuzz/corpus/<target> (never into the tree); crashes to
# build-fuzz/artifacts/<target>/. A crash found is fixed, then its file is copied into
# tests/fuzz/regressions/<target>/ so that the fuzz_corpus_replay test keeps it fixed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CBOSTM_FUZZ_BUILD_DIR:-$root/build-fuzz}"
runs="${FUZZ_RUNS:-1000000}"
seconds="${FUZZ_SECONDS:-600}"
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(pcd ply png tiff pgm site template predictions bag bag_messages)

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="${CXX:-clang++-14}" \
  -DCBOSTM_FUZZ=ON -DCBOSTM_BUILD_BENCHMARKS=OFF >/dev/null
for t in "${targets[@]}"; do cmake --build "$build" -j2 --target "fuzz_$t"; done

# A 16 MB quarantine instead of ASan's 256 MB: a use after free within one input is still caught
# (an input allocates far less), and the fuzzer runs about a third faster on this machine, where
# touching fresh pages is dear (measured: docs/fuzzing.md). Set ASAN_OPTIONS to override.
export ASAN_OPTIONS="${ASAN_OPTIONS:-quarantine_size_mb=16}"

for t in "${targets[@]}"; do
  mkdir -p "$build/corpus/$t" "$build/artifacts/$t"
  echo "== fuzz_$t: up to $runs executions or $seconds s"
  # -rss_limit_mb: a reader must stay far below it on any input of up to -max_len bytes. A bag's
  # header record alone is 4 KB and each message definition is stored twice: its seeds are larger.
  max_len=16384
  # bag_messages's seeds are one message each (or a whole bag for the framing check).
  [ "$t" = bag ] || [ "$t" = bag_messages ] && max_len=65536
  "$build/tests/fuzz/fuzz_$t" -runs="$runs" -max_total_time="$seconds" -max_len="$max_len" -rss_limit_mb=1024 \
    -timeout=10 -print_final_stats=1 -artifact_prefix="$build/artifacts/$t/" \
    "$build/corpus/$t" "$root/tests/fuzz/corpus/$t" "$root/tests/fuzz/regressions/$t"
done

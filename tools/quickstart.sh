#!/usr/bin/env bash
# From a clean clone: install what is missing, build, make the sample dataset with the simulator,
# then score the classifier on it. Results land in build/sample-report/ (report.md, metrics.json).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CBOSTM_BUILD_DIR:-$root/build}"
bash "$root/tools/install-deps.sh"
CBOSTM_BUILD_DIR="$build" bash "$root/tools/build.sh"
cboscan="$build/tools/cboscan/cboscan"
dataset="$build/sample"
if [ ! -f "$dataset/site.yaml" ]; then
  "$cboscan" synth --out "$dataset" --seed 1 --train 10 --test 20
fi
"$cboscan" eval "$dataset" --out "$build/sample-report"
echo "quickstart: report in $build/sample-report/report.md"

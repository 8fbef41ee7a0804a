#!/bin/sh
# The 100-hour patrol run of docs/patrol.md, end to end: simulate the stream (once), record the
# templates (the doors' closed ones with the leaf model as reference), patrol, and score the run.
# Usage: tests/map/long_run/run.sh OUT_DIR [CBOSCAN] [SEED] [WIDTHxHEIGHT]
# SEED (default 7, the stream of docs/patrol.md; 8 is its second stream) and the frame size (default
# 640x480, the Astra's own: about 5 minutes on 2 cores, 2 GB in OUT_DIR; 320x240: about 2 minutes,
# 160 MB) are used when OUT_DIR/long is simulated, i.e. on the first run into OUT_DIR.
set -eu
out=$1
here=$(cd "$(dirname "$0")" && pwd)
cboscan=${2:-$here/../../../build/tools/cboscan/cboscan}
seed=${3:-7}
size=${4:-640x480}
case "$size" in
  [0-9]*x[0-9]*) ;;
  *) echo "run.sh: frame size '$size': expected WIDTHxHEIGHT, e.g. 640x480" >&2; exit 2 ;;
esac
width=${size%x*}
height=${size#*x}
mkdir -p "$out"
cd "$out"
[ -d long ] || "$cboscan" synth --patrol --out long --hours 100 --visit-seconds 720 --changes-per-hour 0.15 \
  --train 10 --width "$width" --height "$height" --seed "$seed" > synth.log 2>&1
rm -rf long/templates map.db map.db-wal map.db-shm
python3 "$here/prepare_site.py" long/site.yaml long/site-patrol.yaml
for d in long/templates-train/*/*; do
  obj=$(basename "$(dirname "$d")")
  label=$(basename "$d")
  if [ "$label" = closed ] && [ -f "long/references/$obj.pcd" ]; then
    "$cboscan" record "$d" --site long/site-patrol.yaml --object "$obj" --label "$label" \
      --reference-model "long/references/$obj.pcd" --templates long/templates > /dev/null
  else
    "$cboscan" record "$d" --site long/site-patrol.yaml --object "$obj" --label "$label" --templates long/templates > /dev/null
  fi
done
"$cboscan" patrol --site long/site-patrol.yaml --templates long/templates --map map.db --utc-offset +00:00 \
  long/stream > alerts.jsonl 2> patrol.err
tail -n 1 patrol.err
python3 "$here/evaluate.py" long/site-patrol.yaml long/stream map.db 0 | tee evaluate.txt
"$cboscan" map export --map map.db --format csv --out obs.csv
"$cboscan" metrics obs.csv --site long/site-patrol.yaml > metrics.txt
grep -A5 '^Model  ' metrics.txt | tail -n 3

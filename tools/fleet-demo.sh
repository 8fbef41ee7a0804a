#!/usr/bin/env bash
# The fleet on one laptop (docs/fleet.md): a Mosquitto broker on the loopback address, the central
# map's server, and three simulated robots patrolling their own streams into their own maps while
# publishing to it; then the central map as an operator sees it. Stops everything it started.
#
#   tools/fleet-demo.sh [OUT_DIR] [CBOSCAN]      # default: a temp dir, build/tools/cboscan/cboscan
set -euo pipefail

here=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$(mktemp -d /tmp/cbostm-fleet-demo.XXXXXX)}
cboscan=${2:-$here/build/tools/cboscan/cboscan}
broker_bin=$(command -v mosquitto || echo /usr/sbin/mosquitto)
[ -x "$cboscan" ] || { echo "fleet-demo: no $cboscan (build it: docs/building.md)" >&2; exit 2; }
[ -x "$broker_bin" ] || { echo "fleet-demo: no mosquitto (tools/install-deps.sh)" >&2; exit 2; }
mkdir -p "$out"
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT

# A free port on the loopback address.
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
printf 'listener %s 127.0.0.1\nallow_anonymous true\npersistence false\n' "$port" > "$out/mosquitto.conf"
"$broker_bin" -c "$out/mosquitto.conf" > "$out/mosquitto.log" 2>&1 &
pids+=($!)

# Half an hour of patrol: three robots, one inspection a minute each, small frames.
if [ ! -d "$out/data/stream" ]; then
  "$cboscan" synth --patrol --out "$out/data" --hours 0.5 --visit-seconds 60 --changes-per-hour 2 --train 4 \
             --width 320 --height 240 --seed 7 > /dev/null
  python3 "$here/tests/map/long_run/prepare_site.py" "$out/data/site.yaml" "$out/data/site-patrol.yaml"
  for d in "$out"/data/templates-train/*/*; do
    obj=$(basename "$(dirname "$d")"); label=$(basename "$d")
    "$cboscan" record "$d" --site "$out/data/site-patrol.yaml" --object "$obj" --label "$label" \
               --templates "$out/data/templates" > /dev/null
  done
fi
site=$out/data/site-patrol.yaml
broker=mqtt://127.0.0.1:$port

"$cboscan" fleet serve --broker "$broker" --map "$out/central.db" --site "$site" --idle-exit 5 \
           2> "$out/fleet-serve.log" &
server=$!
pids+=($server)
robots=()
for r in r1 r2 r3; do
  "$cboscan" patrol --quiet --site "$site" --templates "$out/data/templates" --map "$out/$r.db" --robot "$r" \
             --utc-offset +00:00 --publish "$broker" "$out/data/stream/$r" > "$out/$r.alerts.jsonl" 2> "$out/$r.log" &
  robots+=($!)
done
for p in "${robots[@]}"; do wait "$p"; done
wait "$server" || true
cat "$out/fleet-serve.log" | tail -6
echo
"$cboscan" map show --map "$out/central.db"
echo
"$cboscan" map alerts --map "$out/central.db"
echo "fleet-demo: robots' maps, central map and logs in $out"

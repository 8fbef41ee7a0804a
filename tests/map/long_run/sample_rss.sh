#!/bin/sh
# Samples a running patrol: elapsed seconds, frames committed to the map, resident memory (kB).
# Usage: sample_rss.sh PID MAP.db [SECONDS_BETWEEN_SAMPLES]
pid=$1 map=$2 every=${3:-5}
start=$(date +%s)
echo "seconds frames rss_kb"
while kill -0 "$pid" 2>/dev/null; do
  rss=$(awk '/^VmRSS/ {print $2}' /proc/"$pid"/status 2>/dev/null)
  frames=$(python3 -c "import sqlite3,sys; c=sqlite3.connect('file:'+sys.argv[1]+'?mode=ro', uri=True); print(c.execute('SELECT count(*) FROM frames').fetchone()[0])" "$map" 2>/dev/null)
  [ -n "$rss" ] && echo "$(( $(date +%s) - start )) ${frames:-0} $rss"
  sleep "$every"
done

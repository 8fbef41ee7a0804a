#!/usr/bin/env python3
"""Runs a patrol and samples its resident memory against the frames committed to its map.

Starts the command itself (so the sampled process is the patrol, nobody else's), samples VmRSS
and the map's frame count every 20 ms into OUT.txt, and prints the memory at the first, middle and
last frames sampled, and the peak (getrusage) once the patrol has exited.
Usage: sample_rss.py MAP.db OUT.txt -- cboscan patrol ... --map MAP.db ...
"""
import resource
import sqlite3
import subprocess
import sys
import time

db, out_path = sys.argv[1:3]
cmd = sys.argv[sys.argv.index("--") + 1:]
p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL)
t0 = time.time()
samples = []
while p.poll() is None:
    try:
        rss = next(int(line.split()[1]) for line in open(f"/proc/{p.pid}/status") if line.startswith("VmRSS"))
        c = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
        n = c.execute("SELECT count(*) FROM frames").fetchone()[0]
        c.close()
        samples.append((time.time() - t0, n, rss))
    except (OSError, sqlite3.Error, StopIteration):
        pass  # not started yet, or the map not created yet
    time.sleep(0.02)
with open(out_path, "w") as f:
    f.write("seconds frames rss_kb\n")
    for s in samples:
        f.write(f"{s[0]:.2f} {s[1]} {s[2]}\n")
seen = [s for s in samples if s[1] > 0]
if not seen:
    sys.exit(f"no sample with a committed frame (exit status {p.returncode})")
last = seen[-1][1]
for what, target in (("first", seen[0][1]), ("middle", last // 2), ("last", last)):
    s = min((s for s in seen if s[1] >= target), key=lambda s: s[1])
    print(f"{what}: frame {s[1]}, RSS {s[2]} kB")
print(f"peak RSS {resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss} kB; exit status {p.returncode}")

#!/usr/bin/env python3
"""Explains a long run's false alarms: for each alert evaluate.py matches to no oracle episode, the
observations that raised it (robot, label, true label, score, runner-up, points) and what it was:

  in order   the raising observations' true labels were all in order: a false alarm proper
  fragment   the object truly showed that kind: a true episode alerted twice, because misreads
             cleared the first alert early (or the alert came before the episode's first frame)

Then the misreads per model and robot (how often a frame's label is not its true label).
Usage: explain.py SITE.yaml STREAM_DIR MAP.db [UTC_OFFSET_MINUTES]
"""
import collections
import os
import sqlite3
import subprocess
import sys

import yaml

site_path, stream, db = sys.argv[1:4]
offset = sys.argv[4] if len(sys.argv) > 4 else "0"
here = os.path.dirname(os.path.abspath(__file__))
out = subprocess.run([sys.executable, os.path.join(here, "evaluate.py"), site_path, stream, db, offset],
                     check=True, capture_output=True, text=True).stdout
false_ids = [int(line.split()[0][1:]) for line in out.splitlines() if line.strip().startswith("#")]

site = yaml.safe_load(open(site_path))
objects = {o["id"]: o for o in site["objects"]}
offset_min = int(offset)


def allowed(obj, stamp):
    e = obj.get("expect") or {}
    s = e.get("state", [])
    states = s if isinstance(s, list) else [s]
    windows = e.get("during") or []
    m = int(((stamp + offset_min * 60) % 86400) // 60)

    def inside(w):
        a, b = w.split("-")
        lo, hi = int(a[:2]) * 60 + int(a[3:]), int(b[:2]) * 60 + int(b[3:])
        return lo <= m < hi if lo <= hi else (m >= lo or m < hi)

    return states if (not windows or any(inside(w) for w in windows)) else []


def in_order(obj, label, stamp):
    state = obj.get("states", {}).get(label, label)
    a = allowed(obj, stamp)
    if state in ("missing", "obstructed") and state not in a:
        return False
    return not a or state in a


con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
kinds = collections.Counter()
print(f"{len(false_ids)} false alarms")
for a in false_ids:
    obj_id, kind, raised = con.execute("SELECT object_id, kind, raised FROM alerts WHERE id = ?", (a,)).fetchone()
    rows = con.execute(
        "SELECT o.robot, o.label, o.truth, o.score, o.runner_up, o.runner_up_score, o.points, o.stamp FROM observations o"
        " JOIN alert_observations ao ON ao.observation_id = o.id WHERE ao.alert_id = ? AND ao.role = 'raised'"
        " ORDER BY o.stamp", (a,)).fetchall()
    obj = objects[obj_id]
    what = "in order" if all(in_order(obj, r[2], r[7]) for r in rows) else "fragment"
    kinds[what] += 1
    seen = "; ".join(f"{r[0]} {r[1]} (true {r[2]}) {r[3]:.3f} vs {r[4]} {r[5]:.3f}, {r[6]} pts" for r in rows)
    print(f"  #{a} {obj_id} {kind}: {what}: {seen}")
print("  " + ", ".join(f"{n} {k}" for k, n in sorted(kinds.items())))

print("misreads per model and robot (label != true label):")
stats = collections.defaultdict(lambda: [0, 0])
for model, robot, label, truth in con.execute(
        "SELECT b.model, o.robot, o.label, o.truth FROM observations o JOIN objects b ON b.id = o.object_id"
        " WHERE o.truth != ''"):
    s = stats[(model, robot)]
    s[0] += label != truth
    s[1] += 1
for (model, robot), (bad, n) in sorted(stats.items()):
    print(f"  {model:13s} {robot}: {bad:4d} of {n:4d} ({100.0 * bad / n:.1f} %)")

#!/usr/bin/env python3
"""Checks a long patrol run against the truth of the synthetic stream.

The oracle runs the detector's rules (docs/patrol.md) on the TRUE labels of each frame's inspected
object (the truth sidecars), so its alert episodes are exactly the injected changes a perfect
classifier would have to report: a change is only seen when it lasts for `confirm` visits. Each
oracle episode must match exactly one alert in the map (same object and kind, raised while the
episode lasts) that is cleared once, when or after the episode ends (open at the end if the episode
is); an episode with two alerts was cleared early by misreads and raised again; alerts in the map
that match no episode are false alarms.
Usage: evaluate.py SITE.yaml STREAM_DIR MAP.db [UTC_OFFSET_MINUTES]
"""
import glob
import os
import sqlite3
import sys

import yaml

site_path, stream, db = sys.argv[1:4]
offset_min = int(sys.argv[4]) if len(sys.argv) > 4 else 0
site = yaml.safe_load(open(site_path))
objects = {o["id"]: o for o in site["objects"]}


def minute(stamp):
    return int(((stamp + offset_min * 60) % 86400) // 60)


def window(text):
    a, b = text.split("-")
    start = int(a[:2]) * 60 + int(a[3:])
    end = int(b[:2]) * 60 + int(b[3:])
    return start, end


def in_window(w, m):
    s, e = w
    return s <= m < e if s <= e else (m >= s or m < e)


def kind_of(obj, label, stamp):
    """The state kind of one observation, as AnomalyDetector's assess() decides it (no poses here)."""
    e = obj.get("expect")
    state = obj.get("states", {}).get(label, label)
    allowed = []
    if e:
        windows = [window(w) for w in (e.get("during") or [])]
        inside = not windows or any(in_window(w, minute(stamp)) for w in windows)
        if inside:
            s = e.get("state", [])
            allowed = s if isinstance(s, list) else [s]
    if label == "unknown":
        return "unknown"
    if state == "missing" and "missing" not in allowed:
        return "missing"
    if state == "obstructed" and "obstructed" not in allowed:
        return "obstructed"
    if allowed and state not in allowed:
        return "unexpected_state"
    return None


visits = []
for path in glob.glob(os.path.join(stream, "*", "*.truth.yaml")):
    t = yaml.safe_load(open(path))
    visits.append((t["stamp"], t["object"], t["label"]))
visits.sort()

# Oracle episodes with the confirm hysteresis, per object and kind.
episodes = []  # [object, kind, first_seen, raised, cleared]
tracks = {}
for stamp, obj_id, label in visits:
    obj = objects[obj_id]
    confirm = (obj.get("expect") or {}).get("confirm", 2)
    k = kind_of(obj, label, stamp)
    for kind in ("missing", "obstructed", "unexpected_state", "unknown"):
        tr = tracks.setdefault((obj_id, kind), {"open": None, "streak": 0, "first": None})
        shows = k == kind
        if shows == (tr["open"] is not None):
            tr["streak"], tr["first"] = 0, None
            continue
        if tr["streak"] == 0:
            tr["first"] = stamp
        tr["streak"] += 1
        if tr["streak"] < confirm:
            continue
        if shows:
            ep = [obj_id, kind, tr["first"], stamp, None]
            episodes.append(ep)
            tr["open"] = ep
        else:
            tr["open"][4] = stamp
            tr["open"] = None
        tr["streak"], tr["first"] = 0, None

con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
alerts = con.execute("SELECT id, object_id, kind, raised, cleared FROM alerts ORDER BY raised").fetchall()
used = set()
matched = once = cleared_ok = exact = 0
missed, twice = [], []
for obj_id, kind, first, raised, cleared in episodes:
    end = cleared if cleared is not None else float("inf")
    cands = [a for a in alerts if a[0] not in used and a[1] == obj_id and a[2] == kind and first <= a[3] <= end]
    if not cands:
        missed.append((obj_id, kind, raised, cleared))
        continue
    used.update(c[0] for c in cands)
    matched += 1
    if len(cands) > 1:  # cleared early by misreads and raised again: a fragmented episode
        twice.append((obj_id, kind, raised, cleared, [c[0] for c in cands]))
        continue
    a = cands[0]
    once += 1
    # Cleared once, and not before the episode ended; or open at the end with it.
    if (a[4] is None and cleared is None) or (a[4] is not None and cleared is not None and a[4] >= cleared - 1e-3):
        cleared_ok += 1
    if abs(a[3] - raised) < 1e-3 and ((a[4] is None and cleared is None) or (a[4] is not None and cleared is not None and abs(a[4] - cleared) < 1e-3)):
        exact += 1
false_alarms = [a for a in alerts if a[0] not in used]
changes = yaml.safe_load(open(os.path.join(stream, "changes.yaml")))["changes"] or []
frames, skipped, obs = con.execute(
    "SELECT (SELECT count(*) FROM frames WHERE status='ok'), (SELECT count(*) FROM frames WHERE status='skipped'),"
    " (SELECT count(*) FROM observations)").fetchone()
print(f"stream: {len(visits)} frames, {len(changes)} injected state changes")
print(f"map: {frames} frames processed, {skipped} skipped, {obs} observations, {len(alerts)} alerts")
print(f"oracle alert episodes (true labels, confirm rule): {len(episodes)}")
print(f"  alerted: {matched}, of which exactly once: {once}, and cleared once, not before the episode ended: "
      f"{cleared_ok}, at the very same raise and clear times: {exact}")
print(f"  missed: {len(missed)}")
for m in missed:
    print(f"    {m}")
print(f"  alerted more than once (cleared early by misreads, raised again): {len(twice)}")
for t in twice:
    print(f"    {t[:4]} alerts {t[4]}")
print(f"false alarms (map alerts matching no episode): {len(false_alarms)}")
for a in false_alarms:
    print(f"    #{a[0]} {a[1]} {a[2]} raised {a[3]:.0f} cleared {a[4]}")

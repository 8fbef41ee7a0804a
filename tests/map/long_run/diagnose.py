#!/usr/bin/env python3
"""Where a long run's misreads come from: each observation of the map against its frame's truth.

  localisation  how far the believed sensor pose (sidecar base_pose x the site's nominal mount)
                puts the object's area from where the true sensor pose (sidecar sensor_pose) sees it,
                in 2 cm bins, with the labels read (per model)
  view          share of the area's voxel centres inside the camera's field of view (VIEWPOINT of the
                frame, 60 x 49.5 deg, 0.6 m on), and the share of misread frames
  door angles   the true opening angle (sidecar angle:) of closed / open_22.5 doors and the labels read
  window sashes which sashes are open and how wide, and the labels read

Usage: diagnose.py SITE.yaml MAP.db
"""
import collections
import math
import sqlite3
import sys

import yaml

site_path, db = sys.argv[1:3]
site = yaml.safe_load(open(site_path))
objects = {o["id"]: o for o in site["objects"]}


def rot_rpy(rpy):  # R = Rz(yaw) Ry(pitch) Rx(roll), degrees
    r, p, y = (math.radians(v) for v in rpy)
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def rot_quat(w, x, y, z):
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def compose(a, b):  # (R, t) poses
    ra, ta = a
    rb, tb = b
    return ([[sum(ra[i][k] * rb[k][j] for k in range(3)) for j in range(3)] for i in range(3)],
            [sum(ra[i][k] * tb[k] for k in range(3)) + ta[i] for i in range(3)])


def to_local(pose, p):  # pose^-1 * p
    r, t = pose
    d = [p[i] - t[i] for i in range(3)]
    return [sum(r[k][i] * d[k] for k in range(3)) for i in range(3)]


def viewpoint(pcd):
    with open(pcd, "rb") as f:
        for line in f:
            if line.startswith(b"VIEWPOINT"):
                v = [float(x) for x in line.split()[1:]]
                return rot_quat(*v[3:]), v[:3]
            if line.startswith(b"DATA"):
                break
    raise SystemExit(f"{pcd}: no VIEWPOINT")


def voxel_centres(obj):
    a = obj["area"]
    r = rot_rpy(a.get("rpy", [0, 0, 0]))
    nx, ny, nz = obj["grid"]
    for i in range(nx):
        for j in range(ny):
            for k in range(nz):
                local = [((i + 0.5) / nx - 0.5) * a["size"][0], ((j + 0.5) / ny - 0.5) * a["size"][1],
                         ((k + 0.5) / nz - 0.5) * a["size"][2]]
                yield [a["center"][q] + sum(r[q][m] * local[m] for m in range(3)) for q in range(3)]


def in_view(W_T_S, obj):
    tx, ty = math.tan(math.radians(30.0)), math.tan(math.radians(49.5 / 2))
    pts = list(voxel_centres(obj))
    seen = 0
    for p in pts:
        x, y, z = to_local(W_T_S, p)
        seen += z > 0.6 and abs(x / z) < tx and abs(y / z) < ty
    return seen / len(pts)


mounts = {name: (rot_rpy(r["sensor"]["rpy"]), r["sensor"]["xyz"]) for name, r in site["robots"].items()}
con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
rows = con.execute("SELECT f.path, o.object_id, o.robot, o.label, o.truth FROM observations o JOIN frames f"
                   " ON f.id = o.frame_id WHERE o.truth != ''").fetchall()
loc = collections.defaultdict(collections.Counter)
view = collections.defaultdict(lambda: [0, 0])
door = collections.defaultdict(collections.Counter)
sash = collections.defaultdict(collections.Counter)
for path, obj_id, robot, label, truth in rows:
    obj = objects[obj_id]
    side = yaml.safe_load(open(path[:-4] + ".truth.yaml"))
    believed = compose((rot_rpy(side["base_pose"]["rpy"]), side["base_pose"]["xyz"]), mounts[robot])
    true = (rot_rpy(side["sensor_pose"]["rpy"]), side["sensor_pose"]["xyz"])
    c = obj["area"]["center"]
    off = math.dist(to_local(believed, c), to_local(true, c))
    loc[(obj["model"], truth, int(off * 50) * 2)][label] += 1
    share = in_view(viewpoint(path), obj)
    b = "all" if share >= 0.999 else ("90-100 %" if share >= 0.9 else ("70-90 %" if share >= 0.7 else "< 70 %"))
    v = view[(obj["model"], b)]
    v[0] += label != truth
    v[1] += 1
    if obj["model"] == "door" and truth in ("closed", "open_22.5"):
        a = float(side.get("angle", 0.0))
        k = "0" if a == 0 else ("0-5" if a < 5 else ("5-11.25" if a < 11.25 else ("11.25-17" if a < 17 else "17+")))
        door[(truth, k)][label] += 1
    if obj["model"] == "window" and truth == "open":
        s = side["sashes"]
        which = "both" if all(x["open"] for x in s.values()) else ("left" if s["left"]["open"] else "right")
        wide = max(x["angle"] for x in s.values())
        sash[(which, "< 60 deg" if wide < 60 else ">= 60 deg")][label] += 1

print("localisation: area offset [cm] by model and true label -> labels read")
for k in sorted(loc):
    print(f"  {k[0]:12s} {k[1]:10s} {k[2]:2d}-{k[2] + 2:2d} cm: {dict(loc[k])}")
print("view: share of the area in the field of view -> misread frames")
for k in sorted(view):
    bad, n = view[k]
    print(f"  {k[0]:12s} {k[1]:9s}: {bad} of {n} ({100.0 * bad / n:.1f} %)")
print("door angles [deg] by true label -> labels read")
for k in sorted(door):
    print(f"  {k[0]:10s} {k[1]:9s}: {dict(door[k])}")
print("window open: sashes -> labels read")
for k in sorted(sash):
    print(f"  {k[0]:5s} {k[1]:9s}: {dict(sash[k])}")

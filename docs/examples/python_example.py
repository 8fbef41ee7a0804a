"""cbostm from Python, cell by cell (the `# %%` cells run one at a time in VS Code or Jupyter).

    PYTHONPATH=build/python python3 docs/examples/python_example.py [FRAME] [--site SITE]
        [--templates DIR] [--map MAP]

Defaults: the real Kinect frame of docs/examples.md (PCL's office1.pcd, in ../shared/data/external)
against docs/examples/office1/site.yaml and its two templates. docs/python.md has the whole API.
"""
# %% Where things are
import argparse
import json
from pathlib import Path

import numpy as np

import cbostm

here = Path(__file__).resolve().parent
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("frame", nargs="?", default=str(here.parents[2] / "shared/data/external/pcl-test-kinect/office1.pcd"))
parser.add_argument("--site", default=str(here / "office1/site.yaml"))
parser.add_argument("--templates", help="template store (default: templates/ beside the site file)")
parser.add_argument("--map", help="a semantic map written by cboscan patrol, to read")
args = parser.parse_args()

# %% 1. The site and its templates
site = cbostm.load_site(args.site)
store = cbostm.TemplateStore(args.templates or Path(args.site).parent / "templates")
inspector = cbostm.Inspector(site, store)  # reads and checks the templates
print(inspector)
for obj in site.objects:
    print(f"  {obj.id} ({obj.model}): labels {obj.labels}, area {obj.size} m")
for t in inspector.templates[:5]:
    print(f"  template {t.object}/{t.label}: {t.occupied} of {t.cells} cells occupied, from {t.source}")

# %% 2. A frame as a numpy array
# Any H x W x 3 (organised) or N x 3 float32 array of x y z in the sensor frame will do: a driver's
# buffer, Open3D's np.asarray(pcd.points), ros_numpy's PointCloud2. Here: a file read by cbostm.
frame = cbostm.read_frame(args.frame)
points, W_T_S = frame.points, frame.W_T_S  # W_T_S: the sensor's pose in the world (the PCD's VIEWPOINT)
print(f"{frame.source}: points {points.shape} {points.dtype}, "
      f"{np.isfinite(points).all(axis=-1).mean():.0%} with a return")

# %% 3. Every object in view: label, state, score, runner-up, pose
results = inspector.inspect(points, W_T_S, source=frame.source)  # the array is read in place, not copied
for r in results:
    line = f"{r.object}: {r.label} (state {r.state}), score {r.score:.3f}"
    if r.runner_up:
        line += f", runner-up {r.runner_up} {r.runner_up_score:.3f}"
    if r.rejected:
        line += f", rejected: best match {r.best_match} below {r.threshold:.3f}"
    if r.pose:
        line += f", pose xyz {np.round(r.pose.xyz, 3)} m fitness {r.pose.fitness:.2f}"
    if r.visibility:
        line += f", seen {r.visibility.seen_share:.0%}"
    print(line)
if not results:
    print("no object with templates in view")

# %% 4. Strided memory is read in place too: x y z of 16-byte points (pcl::PointXYZ, PointCloud2)
xyz_pad = np.zeros(points.shape[:-1] + (4,), np.float32)
xyz_pad[..., :3] = points
same = inspector.inspect(xyz_pad[..., :3], W_T_S, source=frame.source)
print("strided view, same answer:", [r.to_dict() for r in same] == [r.to_dict() for r in results])

# %% 5. What `cboscan classify --json` prints, as a dict
for r in results:
    print(json.dumps(r.to_dict()))

# %% 6. Errors carry the library's message, naming the file
try:
    cbostm.load_site(Path(args.site).with_name("no-such-site.yaml"))
except cbostm.Error as e:
    print("cbostm.Error:", e)

# %% 7. A patrol's semantic map (read-only; cboscan patrol writes it)
if args.map:
    semantic_map = cbostm.SemanticMap(args.map)
    print(semantic_map.counts())
    for obj in semantic_map.objects():
        last = obj.last
        state = f"{last.state} (score {last.score:.3f}, {last.frame})" if last else "never seen"
        print(f"  {obj.id}: {state}, {len(obj.open_alerts)} open alerts")
        for observation in semantic_map.history(obj.id, limit=3):
            print(f"    {observation.stamp:.0f} {observation.robot}: {observation.label} {observation.score:.3f}")
    for alert in semantic_map.alerts(open_only=True):
        print(f"  open alert {alert.kind} on {alert.object}: {alert.detail}")

"""Shared fixtures of the Python binding tests: where cboscan and the sample data are, a small
sample dataset made by `cboscan synth` (the README's, fewer frames), and the CLI's JSON answers.

CTest (tests/python/CMakeLists.txt) sets CBOSTM_CBOSCAN, CBOSTM_SOURCE_DIR, CBOSTM_BUILD_DIR,
CBOSTM_EXTERNAL_DATA and PYTHONPATH=<build>/python; run by hand, the defaults below are the
checkout's build/.
"""
import json
import math
import os
import subprocess
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("CBOSTM_SOURCE_DIR", Path(__file__).resolve().parents[2]))
BUILD_DIR = Path(os.environ.get("CBOSTM_BUILD_DIR", SOURCE_DIR / "build"))
CBOSCAN = os.environ.get("CBOSTM_CBOSCAN", str(BUILD_DIR / "tools/cboscan/cboscan"))
EXTERNAL_DATA = Path(os.environ.get("CBOSTM_EXTERNAL_DATA", SOURCE_DIR.parent / "shared/data/external"))
OFFICE1_FRAME = EXTERNAL_DATA / "pcl-test-kinect/office1.pcd"
OFFICE1_SITE = SOURCE_DIR / "docs/examples/office1/site.yaml"


def cboscan(*args, check=True):
    """Runs cboscan; the completed process (stdout, stderr as text)."""
    r = subprocess.run([CBOSCAN, *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"cboscan {' '.join(map(str, args))} failed ({r.returncode}): {r.stderr}")
    return r


def classify_json(frames, site, templates):
    """`cboscan classify FRAMES --site SITE --templates DIR --json`: its lines per frame, in order."""
    out = cboscan("classify", *frames, "--site", site, "--templates", templates, "--json").stdout
    lines = {}
    for line in out.splitlines():
        lines.setdefault(json.loads(line)["file"], []).append(line)
    return lines


def xyz_rpy(T):
    """x, y, z, roll, pitch, yaw (m, deg; R = Rz Ry Rx) of a 4x4 pose, rounded as one would type them."""
    R = T[:3, :3]
    rpy = [math.atan2(R[2, 1], R[2, 2]), -math.asin(R[2, 0]), math.atan2(R[1, 0], R[0, 0])]
    return [round(v, 4) for v in T[:3, 3]] + [round(math.degrees(a), 4) for a in rpy]


def assert_same(cli, ours, path="$"):
    """The CLI's JSON value and to_dict()'s: the same keys in the same order, equal strings and
    booleans, numbers within 1e-9 (relative; the CLI prints 10 significant digits)."""
    if isinstance(cli, dict):
        assert isinstance(ours, dict), path
        assert list(cli) == list(ours), path
        for k in cli:
            assert_same(cli[k], ours[k], f"{path}.{k}")
    elif isinstance(cli, list):
        assert isinstance(ours, list) and len(cli) == len(ours), path
        for i, (a, b) in enumerate(zip(cli, ours)):
            assert_same(a, b, f"{path}[{i}]")
    elif isinstance(cli, bool) or cli is None or isinstance(cli, str):
        assert cli == ours, f"{path}: {cli!r} != {ours!r}"
    else:
        assert isinstance(ours, (int, float)) and not isinstance(ours, bool), path
        assert math.isclose(cli, ours, rel_tol=1e-9, abs_tol=1e-9), f"{path}: {cli} != {ours}"


class Sample:
    """The sample dataset: site.yaml, train/ and test/ frames, and templates recorded from train/
    (with their pose references) by `cboscan eval`, as the README's tour does."""

    def __init__(self, root: Path):
        self.root = root
        self.site = root / "site.yaml"
        self.templates = root / "report/templates"
        self.test_frames = sorted(str(p) for p in (root / "test").rglob("*.pcd"))


@pytest.fixture(scope="session")
def sample(tmp_path_factory):
    root = tmp_path_factory.mktemp("sample")
    # 2 train and 2 test frames per object and label: every object, label and robot, in seconds.
    # CBOSTM_SAMPLE_FRAMES=10,20 makes the README's whole sample dataset (minutes).
    train, test = os.environ.get("CBOSTM_SAMPLE_FRAMES", "2,2").split(",")
    cboscan("synth", "--out", root / "data", "--seed", 1, "--train", train, "--test", test)
    cboscan("eval", root / "data", "--out", root / "data/report")
    return Sample(root / "data")


@pytest.fixture(scope="session")
def office1():
    if not OFFICE1_FRAME.exists():
        pytest.skip(f"{OFFICE1_FRAME} not present")
    return OFFICE1_FRAME

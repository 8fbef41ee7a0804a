"""Depth images from numpy: inspect_depth gives cboscan classify's answer for the same image as a
16-bit PNG, whichever way the camera is given."""
import json
import struct
import types
import zlib

import numpy as np
import pytest

import cbostm
from conftest import cboscan, xyz_rpy


def write_png16(path, depth):
    """A 16-bit greyscale PNG (what ROS and most RGB-D datasets store), without an imaging library."""
    h, w = depth.shape
    raw = b"".join(b"\x00" + row.astype(">u2").tobytes() for row in depth)

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 16, 0, 0, 0, 0)) +
                     chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


@pytest.fixture(scope="module")
def depth_frame(sample, tmp_path_factory):
    """A door frame of the sample as a depth image in millimetres, its camera (fitted to the
    points: u = fx x / z + cx), the PNG and camera file cboscan reads, and the sensor pose."""
    frame = next(f for f in sample.test_frames if "door_101" in f)
    f = cbostm.read_frame(frame)
    p = f.points
    h, w, _ = p.shape
    v, u = np.mgrid[0:h, 0:w]
    ok = np.isfinite(p).all(axis=2)
    fx, cx = np.polyfit((p[..., 0] / p[..., 2])[ok], u[ok], 1)
    fy, cy = np.polyfit((p[..., 1] / p[..., 2])[ok], v[ok], 1)
    depth = np.where(ok, np.round(np.nan_to_num(p[..., 2]) * 1000), 0).astype(np.uint16)
    tmp = tmp_path_factory.mktemp("depth")
    png = tmp / "door.png"
    write_png16(png, depth)
    camera = tmp / "camera.json"  # BOP's camera file: depth_scale in millimetres per unit
    K = {"fx": fx, "fy": fy, "cx": cx, "cy": cy}
    camera.write_text(json.dumps(dict(K, width=w, height=h, depth_scale=1.0)))
    return types.SimpleNamespace(depth=depth, K=K, png=png, camera=camera, W_T_S=xyz_rpy(f.W_T_S))


def test_depth_array_is_cboscan_on_the_png(sample, depth_frame):
    d = depth_frame
    cli = cboscan("classify", d.png, "--site", sample.site, "--templates", sample.templates, "--json",
                  "--intrinsics", d.camera, "--sensor-pose", ",".join(map(str, d.W_T_S))).stdout.splitlines()
    assert cli and all(json.loads(line)["visibility"] is not None for line in cli)
    inspector = cbostm.Inspector(sample.site, sample.templates)
    source = str(d.png)
    # The camera as a file, a dict, a tuple, an object with fx fy cx cy: the same answer.
    K = d.K
    for camera in (str(d.camera), d.camera, K, (K["fx"], K["fy"], K["cx"], K["cy"]), types.SimpleNamespace(**K)):
        got = inspector.inspect_depth(d.depth, camera, W_T_S=d.W_T_S, source=source)
        assert [r.to_json() for r in got] == cli, camera
    # Through the file, as cboscan reads it.
    assert [r.to_json() for r in inspector.inspect_file(d.png, W_T_S=d.W_T_S, intrinsics=d.camera)] == cli
    # A strided view of the same pixels (every other column of a wider image) is read in place.
    wide = np.zeros((d.depth.shape[0], d.depth.shape[1] * 2), np.uint16)
    wide[:, ::2] = d.depth
    got = inspector.inspect_depth(np.ascontiguousarray(wide[:, ::2]), K, W_T_S=d.W_T_S, source=source)
    assert [r.to_json() for r in got] == cli
    got = inspector.inspect_depth(wide[:, ::2], K, W_T_S=d.W_T_S, source=source)  # copied: pixels not adjacent
    assert [r.to_json() for r in got] == cli


def test_float_depth_in_metres(sample, depth_frame):
    """float32 depth defaults to metres (depth_scale 1), uint16 to millimetres (0.001)."""
    d = depth_frame
    inspector = cbostm.Inspector(sample.site, sample.templates)
    mm = inspector.inspect_depth(d.depth, d.K, W_T_S=d.W_T_S)
    metres = inspector.inspect_depth(d.depth.astype(np.float32) / 1000, d.K, W_T_S=d.W_T_S)
    scaled = inspector.inspect_depth(d.depth.astype(np.float32), d.K, 0.001, W_T_S=d.W_T_S)
    assert [r.label for r in metres] == [r.label for r in mm] == [r.label for r in scaled]
    assert [r.to_json() for r in scaled] == [r.to_json() for r in mm]

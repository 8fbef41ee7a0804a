"""The bindings give cboscan classify's answers: on every test frame of the sample dataset and on
the real office1 Kinect frame, from the file and from the same points as a numpy array."""
import json

import numpy as np

import cbostm
from conftest import OFFICE1_SITE, assert_same, classify_json, cboscan, xyz_rpy


def check_against_cli(results, lines, site):
    assert len(results) == len(lines)
    for r, line in zip(results, lines):
        cli = json.loads(line)
        assert_same(cli, r.to_dict())
        assert r.to_json() == line  # the very line cboscan prints
        assert r.state == site.object(r.object).states[r.label]


def test_every_sample_test_frame_from_files(sample):
    lines = classify_json(sample.test_frames, sample.site, sample.templates)
    site = cbostm.load_site(sample.site)
    inspector = cbostm.Inspector(site, cbostm.TemplateStore(sample.templates))
    compared = 0
    for frame in sample.test_frames:
        results = inspector.inspect_file(frame)
        check_against_cli(results, lines.get(frame, []), site)
        compared += len(results)
    assert compared >= len(sample.test_frames)
    # Poses, openings and visibility are among what was compared.
    everything = [json.loads(line) for frame_lines in lines.values() for line in frame_lines]
    assert any("pose" in d for d in everything) and any("angle" in d for d in everything)
    assert any(d["visibility"] is not None for d in everything)
    assert any(d["rejected"] for d in everything)


def test_every_sample_test_frame_from_numpy(sample):
    lines = classify_json(sample.test_frames, sample.site, sample.templates)
    site = cbostm.load_site(sample.site)
    inspector = cbostm.Inspector(site, cbostm.TemplateStore(sample.templates))
    for frame in sample.test_frames:
        f = cbostm.read_frame(frame)
        assert f.points.shape == (480, 640, 3) and f.points.dtype == np.float32
        check_against_cli(inspector.inspect(f.points, f.W_T_S, source=frame), lines.get(frame, []), site)


def test_classify_file_is_cboscan_classify(sample):
    frames = sample.test_frames[::7]
    lines = classify_json(frames, sample.site, sample.templates)
    site = cbostm.load_site(sample.site)
    for frame in frames:
        check_against_cli(cbostm.classify_file(frame, sample.site, sample.templates), lines[frame], site)


def test_the_real_office1_frame(office1):
    templates = OFFICE1_SITE.parent / "templates"
    lines = classify_json([office1], OFFICE1_SITE, templates)[str(office1)]
    site = cbostm.load_site(OFFICE1_SITE)
    results = cbostm.classify_file(str(office1), str(OFFICE1_SITE))  # templates/ beside the site file
    check_against_cli(results, lines, site)
    assert [(r.object, r.label) for r in results] == [("office_door", "closed")]
    f = cbostm.read_frame(office1)
    inspector = cbostm.Inspector(str(OFFICE1_SITE), str(templates))
    check_against_cli(inspector.inspect(f.points, f.W_T_S, source=str(office1)), lines, site)


def test_sensor_pose_given_or_from_the_site_robot(sample):
    """W_T_S as --sensor-pose, and robot + base_pose as --robot --base-pose (W_T_S = W_T_R R_T_S
    with the robot's mount in the site file), for files and arrays."""
    frame = next(f for f in sample.test_frames if "door_101" in f)
    inspector = cbostm.Inspector(str(sample.site), str(sample.templates))
    f = cbostm.read_frame(frame)
    sensor = xyz_rpy(f.W_T_S)
    cli = cboscan_lines(sample, frame, "--sensor-pose", ",".join(map(str, sensor)))
    assert cli, "the door is in view from near the frame's own pose"
    assert [r.to_json() for r in inspector.inspect_file(frame, W_T_S=sensor)] == cli
    assert [r.to_json() for r in inspector.inspect(f.points, sensor, source=frame)] == cli

    robot = next(r for r in inspector.site.robots if r.name == "r1")
    base = xyz_rpy(f.W_T_S @ np.linalg.inv(robot.R_T_S))
    cli = cboscan_lines(sample, frame, "--robot", "r1", "--base-pose", ",".join(map(str, base)))
    assert cli
    assert [r.to_json() for r in inspector.inspect_file(frame, robot="r1", base_pose=base)] == cli
    assert [r.to_json() for r in inspector.inspect(f.points, robot="r1", base_pose=base, source=frame)] == cli
    W_T_S = inspector.site.sensor_pose("r1", base)
    assert [r.to_json() for r in inspector.inspect(f.points, W_T_S, source=frame)] == cli


def cboscan_lines(sample, frame, *options):
    out = cboscan("classify", frame, "--site", sample.site, "--templates", sample.templates, "--json", *options)
    return out.stdout.splitlines()

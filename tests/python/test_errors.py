"""The library's errors raise cbostm.Error (a RuntimeError) with its message as it is: the same
message cboscan prints after "cboscan: error: ", naming the file."""
import numpy as np
import pytest

import cbostm
from conftest import cboscan


def cli_error(*args):
    r = cboscan(*args, check=False)
    assert r.returncode == 1, r.stderr
    prefix = "cboscan: error: "
    line = r.stderr.strip().splitlines()[-1]
    assert line.startswith(prefix), r.stderr
    return line[len(prefix):]


def test_error_is_a_runtime_error():
    assert issubclass(cbostm.Error, RuntimeError)
    assert cbostm.Error.__module__ == "cbostm"


def test_bad_site_file(tmp_path, sample):
    site = tmp_path / "site.yaml"
    site.write_text("objects:\n  - id: door\n    model: door\n    area: { center: [0, 0], size: [1, 1, 1] }\n"
                    "    grid: [2, 2, 2]\n    labels: [a, b]\n")
    with pytest.raises(cbostm.Error) as e:
        cbostm.load_site(site)
    assert str(site) in str(e.value)
    assert str(e.value) == cli_error("classify", sample.test_frames[0], "--site", site)
    with pytest.raises(cbostm.Error, match="no such file"):
        cbostm.load_site(tmp_path / "missing.yaml")


def test_bad_frame_file(tmp_path, sample):
    frame = tmp_path / "broken.pcd"
    frame.write_bytes(b"# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                      b"WIDTH 10\nHEIGHT 1\nPOINTS 10\nDATA binary\n\x00\x00")
    with pytest.raises(cbostm.Error) as e:
        cbostm.classify_file(frame, sample.site, sample.templates)
    assert str(frame) in str(e.value)
    assert str(e.value) == cli_error("classify", frame, "--site", sample.site, "--templates", sample.templates)
    with pytest.raises(cbostm.Error, match="broken.pcd"):
        cbostm.read_frame(frame)


def test_unknown_object_and_robot(sample):
    inspector = cbostm.Inspector(sample.site, sample.templates)
    points = np.zeros((10, 3), np.float32)
    with pytest.raises(cbostm.Error) as e:
        inspector.inspect(points, object="door_999")
    assert "door_999" in str(e.value) and "door_101" in str(e.value)  # names the known ids
    assert str(e.value) == cli_error("classify", sample.test_frames[0], "--site", sample.site, "--templates",
                                     sample.templates, "--object", "door_999")
    with pytest.raises(cbostm.Error, match="r9"):
        inspector.inspect(points, robot="r9", base_pose=[0, 0, 0, 0, 0, 0])
    with pytest.raises(cbostm.Error, match="door_999"):
        inspector.site.object("door_999")


def test_no_templates(tmp_path, sample):
    inspector = cbostm.Inspector(sample.site, tmp_path / "empty")
    assert inspector.template_count == 0
    with pytest.raises(cbostm.Error, match=str(tmp_path / "empty")):
        inspector.inspect_file(sample.test_frames[0])


def test_template_of_another_site(tmp_path, sample):
    """A template that does not fit the site file is refused naming the template file."""
    bad = tmp_path / "templates/door_101"
    bad.mkdir(parents=True)
    source = next((sample.templates / "door_101").glob("*.yaml"))
    text = source.read_text()
    (bad / source.name).write_text(text.replace("door_101", "door_102", 1) if "door_101" in text else text + "x")
    with pytest.raises(cbostm.Error) as e:
        cbostm.Inspector(sample.site, tmp_path / "templates")
    assert source.name in str(e.value)
    skipped = cbostm.TemplateStore(tmp_path / "templates", skip_bad=True)
    skipped.refresh(cbostm.load_site(sample.site))
    assert skipped.templates == [] and len(skipped.problems) == 1


def test_bad_intrinsics_and_depth(sample):
    inspector = cbostm.Inspector(sample.site, sample.templates)
    depth = np.zeros((4, 6), np.uint16)
    with pytest.raises(TypeError, match="depth"):
        inspector.inspect_depth(depth.astype(np.int32), (500, 500, 3, 2))
    with pytest.raises(ValueError, match="depth"):
        inspector.inspect_depth(np.zeros((4, 6, 1), np.uint16), (500, 500, 3, 2))
    with pytest.raises(ValueError, match="fx"):
        inspector.inspect_depth(depth, {"fy": 500, "cx": 3, "cy": 2})
    with pytest.raises(TypeError, match="intrinsics"):
        inspector.inspect_depth(depth, 500.0)
    with pytest.raises(cbostm.Error, match="^d.png: image is 6x4 but the intrinsics are for 640x480$"):
        inspector.inspect_depth(depth, {"fx": 500, "fy": 500, "cx": 3, "cy": 2, "width": 640, "height": 480},
                                source="d.png")
    with pytest.raises(cbostm.Error, match="^d.png: invalid intrinsics"):
        inspector.inspect_depth(depth, (-500, 500, 3, 2), source="d.png")

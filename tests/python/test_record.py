"""cbostm.record stores the templates cboscan record stores, from files or numpy arrays, all of
them or none."""
import re

import numpy as np
import pytest

import cbostm
from conftest import cboscan


def template_text(path, keep_source=True):
    """A template file without what differs between two recordings of the same frames (when, and
    for arrays, the frame's name)."""
    drop = r"^(recorded_at|checksum)" if keep_source else r"^(recorded_at|checksum|source)"
    return "\n".join(line for line in open(path).read().splitlines() if not re.match(drop, line))


def by_source(store_dir, site):
    store = cbostm.TemplateStore(store_dir)
    store.refresh(site)
    return sorted(store.templates, key=lambda t: t.source)


@pytest.fixture(scope="module")
def train_frames(sample):
    return sorted(str(p) for p in (sample.root / "train/door_101/closed").glob("*.pcd"))


def test_record_files_as_cboscan_record(sample, train_frames, tmp_path):
    site = cbostm.load_site(sample.site)
    cboscan("record", *train_frames, "--site", sample.site, "--object", "door_101", "--label", "closed",
            "--templates", tmp_path / "cli", "--robot", "r1")
    recorded = cbostm.record(site, "door_101", "closed", train_frames, tmp_path / "py", robot="r1")
    assert [t.source for t in recorded] == train_frames
    assert all(t.file and t.file.startswith(str(tmp_path / "py")) for t in recorded)
    cli, ours = by_source(tmp_path / "cli", site), by_source(tmp_path / "py", site)
    assert [(t.source, t.label, t.robot, t.points, t.occupied, t.cells) for t in ours] == \
           [(t.source, t.label, t.robot, t.points, t.occupied, t.cells) for t in cli]
    assert [template_text(t.file) for t in ours] == [template_text(t.file) for t in cli]


def test_record_arrays_as_files(sample, train_frames, tmp_path):
    site = cbostm.load_site(sample.site)
    from_files = cbostm.record(site, "door_101", "closed", train_frames, tmp_path / "files")
    frames = [cbostm.read_frame(f) for f in train_frames]
    from_arrays = [cbostm.record(site, "door_101", "closed", f.points, tmp_path / "arrays", W_T_S=f.W_T_S)[0]
                   for f in frames]
    assert [t.source for t in from_arrays] == ["array 0"] * len(frames)
    assert [template_text(t.file, keep_source=False) for t in from_arrays] == \
           [template_text(t.file, keep_source=False) for t in from_files]


def test_recorded_templates_classify_as_the_cli(sample, tmp_path):
    """Templates of every label recorded from Python (with pose references) answer as cboscan
    record's do, through both stores."""
    site = cbostm.load_site(sample.site)
    for label in ("closed", "open_45", "open_90"):
        frames = sorted(str(p) for p in (sample.root / "train/door_102" / label).glob("*.pcd"))
        cboscan("record", *frames, "--site", sample.site, "--object", "door_102", "--label", label,
                "--templates", tmp_path / "cli", "--reference")
        cbostm.record(site, "door_102", label, frames, tmp_path / "py", reference=True)
    assert all(t.reference for t in by_source(tmp_path / "py", site))
    frames = sorted(str(p) for p in (sample.root / "test/door_102").rglob("*.pcd"))
    cli = cbostm.Inspector(site, cbostm.TemplateStore(tmp_path / "cli"))
    ours = cbostm.Inspector(site, cbostm.TemplateStore(tmp_path / "py"))
    posed = 0
    for f in frames:
        a, b = cli.inspect_file(f), ours.inspect_file(f)
        assert [r.to_json() for r in a] == [r.to_json() for r in b]
        posed += sum(r.pose is not None for r in b)
    assert posed > 0


def test_a_frame_that_barely_shows_the_object_warns(sample, tmp_path):
    site = cbostm.load_site(sample.site)
    with pytest.warns(UserWarning, match=r"array 0: only 0 points in the area of door_101 \(min_area_points 20\)"):
        (t,) = cbostm.record(site, "door_101", "closed", np.zeros((5, 3), np.float32), tmp_path / "t")
    assert t.points == 0 and t.occupied == 0


def test_a_bad_frame_writes_nothing(sample, train_frames, tmp_path):
    site = cbostm.load_site(sample.site)
    with pytest.raises(cbostm.Error, match="missing.pcd"):
        cbostm.record(site, "door_101", "closed", train_frames + [str(tmp_path / "missing.pcd")], tmp_path / "t")
    with pytest.raises(cbostm.Error, match="ajar"):
        cbostm.record(site, "door_101", "ajar", train_frames, tmp_path / "t")
    assert not list((tmp_path / "t").rglob("*.yaml")) if (tmp_path / "t").exists() else True


def test_inspectors_see_new_templates_after_refresh(sample, train_frames, tmp_path):
    """Two inspectors over one TemplateStore: each reads the folder itself, so one refreshing (or
    the store being refreshed) never pulls templates from under the other."""
    site = cbostm.load_site(sample.site)
    store = cbostm.TemplateStore(tmp_path / "t")
    cbostm.record(site, "door_101", "closed", train_frames[:1], store.dir)
    a, b = cbostm.Inspector(site, store), cbostm.Inspector(site, store)
    assert a.template_count == b.template_count == 1 and store.templates == []
    frame = next(f for f in sample.test_frames if "door_101" in f)
    before = [r.to_json() for r in b.inspect_file(frame)]
    cbostm.record(site, "door_101", "open_90", sorted((sample.root / "train/door_101/open_90").glob("*.pcd")), store.dir)
    assert store.refresh(site) and a.refresh()
    assert (a.template_count, b.template_count) == (1 + 2, 1)
    assert [r.to_json() for r in b.inspect_file(frame)] == before
    assert b.refresh() and [t.file for t in b.templates] == [t.file for t in a.templates]
    assert sorted(t.label for t in store.templates) == ["closed", "open_90", "open_90"]

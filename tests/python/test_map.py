"""cbostm.SemanticMap reads what cboscan patrol wrote, as cboscan map shows it."""
import json
import math

import pytest

import cbostm
from conftest import cboscan


@pytest.fixture(scope="module")
def patrol_map(sample, tmp_path_factory):
    path = tmp_path_factory.mktemp("map") / "map.db"
    cboscan("patrol", sample.root / "test/door_101", sample.root / "test/extinguisher_301", "--site", sample.site,
            "--templates", sample.templates, "--map", path, "--quiet")
    return path


def close(a, b):
    return (a is None and b is None) or math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-9)


def test_history_is_cboscan_map_history(patrol_map):
    m = cbostm.SemanticMap(patrol_map)
    for object_id in ("door_101", "extinguisher_301"):
        cli = [json.loads(line) for line in
               cboscan("map", "history", object_id, "--map", patrol_map, "--json").stdout.splitlines()]
        ours = m.history(object_id)
        assert len(ours) == len(cli) > 0
        for o, c in zip(ours, cli):
            assert (o.id, o.frame, o.robot, o.object, o.model, o.label, o.state, o.runner_up, o.rejected, o.points,
                    o.truth) == (c["id"], c["frame"], c["robot"], c["object"], c["model"], c["label"], c["state"],
                                 c["runner_up"], c["rejected"], c["points"], c["truth"])
            for key in ("stamp", "score", "runner_up_score", "seen_share", "hidden_share", "blocker_depth"):
                assert close(getattr(o, key), c[key]), key
            assert (o.pose is None) == (c["pose"] is None)
        assert [o.id for o in m.history(object_id, limit=2)] == [c["id"] for c in cli[-2:]]
    assert any(o.pose is not None for o in m.history("door_101"))


def test_alerts_and_objects(patrol_map, sample):
    m = cbostm.SemanticMap(patrol_map)
    cli = [json.loads(line) for line in cboscan("map", "alerts", "--map", patrol_map, "--json").stdout.splitlines()]
    alerts = m.alerts()
    assert len(alerts) == len(cli) > 0
    for a, c in zip(alerts, cli):
        assert (a.id, a.object, a.kind, a.raised, a.raised_robot, a.detail, a.raised_by, a.cleared, a.cleared_by) == \
               (c["id"], c["object"], c["kind"], c["raised"], c["raised_robot"], c["detail"], c["raised_by"],
                c.get("cleared"), c.get("cleared_by", []))
    assert [a.id for a in m.alerts(open_only=True)] == [a.id for a in alerts if a.cleared is None]
    assert all(a.object == "door_101" for a in m.alerts(object_id="door_101"))
    objects = {o.id: o for o in m.objects()}
    assert set(objects) == {o.id for o in cbostm.load_site(sample.site).objects}  # the site's, seen or not
    assert objects["door_101"].last.id == m.history("door_101")[-1].id
    assert [a.id for a in objects["extinguisher_301"].open_alerts] == \
           [a.id for a in m.alerts(open_only=True, object_id="extinguisher_301")]
    counts = m.counts()
    assert counts.observations == sum(len(m.history(o)) for o in objects)
    assert counts.alerts == len(alerts)


def test_not_a_map(tmp_path):
    bad = tmp_path / "notes.db"
    bad.write_text("not a database")
    with pytest.raises(cbostm.Error, match="notes.db"):
        cbostm.SemanticMap(bad)

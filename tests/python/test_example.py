"""docs/examples/python_example.py runs as docs/python.md says, and prints what cboscan answers."""
import json
import os
import subprocess
import sys

from conftest import SOURCE_DIR, assert_same, cboscan

EXAMPLE = SOURCE_DIR / "docs/examples/python_example.py"


def run_example(*args):
    r = subprocess.run([sys.executable, str(EXAMPLE), *map(str, args)], capture_output=True, text=True,
                       env=dict(os.environ))
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_example_on_the_sample_with_a_map(sample, tmp_path):
    frame = next(f for f in sample.test_frames if "door_101" in f)
    cboscan("patrol", sample.root / "test/door_101", "--site", sample.site, "--templates", sample.templates,
            "--map", tmp_path / "map.db", "--quiet")
    out = run_example(frame, "--site", sample.site, "--templates", sample.templates, "--map", tmp_path / "map.db")
    cli = cboscan("classify", frame, "--site", sample.site, "--templates", sample.templates, "--json").stdout
    printed = [json.loads(line) for line in out.splitlines() if line.startswith("{")]
    assert printed
    assert_same([json.loads(line) for line in cli.splitlines()], printed)
    assert "strided view, same answer: True" in out
    assert "cbostm.Error:" in out and "no-such-site.yaml" in out
    assert "door_101:" in out and "open alerts" in out


def test_example_defaults_on_office1(office1):
    out = run_example()
    assert "office_door: closed (state closed)" in out

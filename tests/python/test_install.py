"""The installed package works from the install tree alone: `cmake --install` into a scratch
prefix, then import cbostm from there (its PYTHONPATH only, no build tree, no LD_LIBRARY_PATH)."""
import os
import subprocess
import sys

from conftest import BUILD_DIR

CMAKE = os.environ.get("CBOSTM_CMAKE", "cmake")


def test_import_from_the_install_tree(tmp_path, sample):
    prefix = tmp_path / "prefix"
    subprocess.run([CMAKE, "--install", str(BUILD_DIR), "--prefix", str(prefix)], check=True, capture_output=True)
    packages = list(prefix.glob("lib/python3*/dist-packages/cbostm"))
    assert len(packages) == 1, list(prefix.rglob("_cbostm*"))
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "LD_LIBRARY_PATH")}
    env["PYTHONPATH"] = str(packages[0].parent)
    frame = sample.test_frames[0]
    code = ("import cbostm, sys; print(cbostm.__file__); "
            "[print(r.to_json()) for r in cbostm.classify_file(*sys.argv[1:])]")
    r = subprocess.run([sys.executable, "-c", code, frame, str(sample.site), str(sample.templates)], env=env,
                       capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0].startswith(str(packages[0]))
    cli = subprocess.run([str(prefix / "bin/cboscan"), "classify", frame, "--site", str(sample.site), "--templates",
                          str(sample.templates), "--json"], capture_output=True, text=True, check=True, env=env)
    assert lines[1:] == cli.stdout.splitlines()
    # The module's libraries come from the prefix (its RPATH), not from the build tree.
    module = next(packages[0].glob("_cbostm*.so"))
    ldd = subprocess.run(["ldd", str(module)], capture_output=True, text=True, check=True).stdout
    cbostm_libs = [line for line in ldd.splitlines() if "libcbostm_" in line]
    assert cbostm_libs and all(str(prefix) in line for line in cbostm_libs), ldd
    assert str(BUILD_DIR / "src") not in ldd  # where the build tree's libraries are

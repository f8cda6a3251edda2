"""`pip install --no-build-isolation ./src/python` into a virtual environment, offline (--no-index),
with the build folder of this build (SOTBENCH_BUILD_DIR), then the installed module used."""
import os
import shutil
import subprocess
import sys

import pytest

from conftest import TINY_VERSION


def test_pip_installs_the_module(tmp_path, tiny_root):
    source, build = os.environ.get("SOTBENCH_SOURCE_ROOT", ""), os.environ.get("SOTBENCH_BUILD_DIR", "")
    if not source or not build:
        pytest.fail("SOTBENCH_SOURCE_ROOT and SOTBENCH_BUILD_DIR must be set (ctest sets them)")
    package = tmp_path / "package"  # a copy: pip builds in the tree it is given
    shutil.copytree(os.path.join(source, "src", "python"), package)
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], check=True)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["SOTBENCH_BUILD_DIR"] = build
    r = subprocess.run([str(venv / "bin" / "pip"), "install", "--no-build-isolation", "--no-index", "--quiet", str(package)],
                       env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    code = ("import sotbench; print(sotbench.__file__); "
            "ds = sotbench.Dataset(%r, %r); print(len(ds.tracklets(split='all'))); "
            "print(sorted(sotbench.trackers())); print(repr(sotbench.learned_trackers_status()))") % (tiny_root, TINY_VERSION)
    r = subprocess.run([str(venv / "bin" / "python"), "-c", code], env=env, cwd=str(tmp_path), capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0].startswith(str(venv)), lines[0]
    assert int(lines[1]) > 0
    assert "kalman" in lines[2] and "p2p-style" in lines[2]

"""Shared fixtures of the Python module's tests (run by ctest, label python; src/python/README.md).

SOTBENCH_BINARY: the `sotbench` program of the same build; SOTBENCH_TINY_ROOT: the tiny preset of
seed 3 that ctest generates once (the fixture tiny_dataset). Each test compares the module with
the matching command on it.
"""
import json
import os
import shutil
import subprocess

import pytest

import sotbench

TINY_VERSION = "v1.0-synth-tiny"


@pytest.fixture(scope="session")
def binary():
    path = os.environ.get("SOTBENCH_BINARY", "")
    if not path or not os.path.exists(path):
        pytest.fail("SOTBENCH_BINARY does not name the sotbench program (ctest sets it)")
    return path


@pytest.fixture(scope="session")
def tiny_root():
    root = os.environ.get("SOTBENCH_TINY_ROOT", "")
    if not root or not os.path.isdir(os.path.join(root, TINY_VERSION)):
        pytest.fail("SOTBENCH_TINY_ROOT does not hold the tiny preset (ctest's fixture tiny_dataset makes it)")
    return root


@pytest.fixture(scope="session")
def tiny(tiny_root):
    with sotbench.Dataset(tiny_root, TINY_VERSION) as ds:
        yield ds


@pytest.fixture
def tiny_copy(tiny_root, tmp_path):
    """A private copy of the tiny dataset (for commands that write into the dataroot)."""
    dst = tmp_path / "tiny"
    shutil.copytree(tiny_root, dst)
    return str(dst)


def run_cli(binary, *args, cwd=None, check=True):
    r = subprocess.run([binary, *map(str, args)], cwd=cwd, capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError("sotbench %s failed (%d): %s" % (" ".join(map(str, args)), r.returncode, r.stderr))
    return r


def tiny_config(root, trackers, variants=None, categories=("Car", "Pedestrian")):
    return {
        "dataset": {"dataroot": root, "version": TINY_VERSION},
        "split": "all",
        "categories": list(categories),
        "trackers": trackers,
        "variants": variants if variants is not None else [
            {"label": "cues-off", "cues": False},
            {"label": "cues-on", "cues": True, "masks": "files"},
        ],
    }


def write_json(path, value):
    with open(path, "w") as f:
        json.dump(value, f)
    return str(path)

"""sotbench.run: the command's run from Python, and trackers written in Python run in process."""
import json
import os
import sys

import numpy as np
import pytest

import sotbench
import tiny_trackers
from conftest import run_cli, tiny_config, write_json


def read(path):
    with open(path, "rb") as f:
        return f.read()


def served(label, cls_name, kwargs=None):
    command = [sys.executable, "-m", "sotbench.serve", "tiny_trackers:" + cls_name]
    if kwargs:
        command.append(json.dumps(kwargs))
    return {"name": "external", "label": label, "params": {"command": command}}


def test_in_process_records_are_the_external_protocol_s(tiny_root, tmp_path):
    inproc = sotbench.run(tiny_config(tiny_root, [{"name": "centroid", "params": {"margin": 0.8}}, {"name": "kalman"}]),
                          trackers={"centroid": tiny_trackers.Centroid}, out=tmp_path / "a", threads=2, progress=False)
    external = sotbench.run(tiny_config(tiny_root, [served("centroid", "Centroid", {"margin": 0.8}), {"name": "kalman"}]),
                            out=tmp_path / "b", threads=2, progress=False)
    assert inproc["failures"] == 0 and external["failures"] == 0 and inproc["evaluated"]
    assert read(inproc["predictions"]) == read(external["predictions"])
    # The tracker moved boxes (the comparison is not of standing still with standing still).
    still = sotbench.run(tiny_config(tiny_root, [{"name": "centroid"}]),
                         trackers={"centroid": tiny_trackers.StandStill}, out=tmp_path / "c", progress=False)
    assert read(still["predictions"]) != read(inproc["predictions"])
    assert inproc["results"]["tables"][0]["rows"][0]["label"] == "centroid [cues-off]"


def test_a_run_is_the_command_s_run(binary, tiny_root, tmp_path):
    config = write_json(tmp_path / "config.json", tiny_config(tiny_root, [{"name": "kalman"}, {"name": "m2track-style"}]))
    # One folder for both (the reports name it): the command's run is moved aside first.
    run_cli(binary, "run", "--config", config, "--out", tmp_path / "py", "--threads", "2")
    os.rename(tmp_path / "py", tmp_path / "cli")
    r = sotbench.run(config, out=str(tmp_path / "py"), threads=1, progress=False)
    for name in ("predictions.jsonl", "failures.json", os.path.join("report", "results.json"), os.path.join("report", "report.md"),
                 os.path.join("report", "tracklets.csv")):
        assert read(tmp_path / "cli" / name) == read(tmp_path / "py" / name), name
    with open(tmp_path / "py" / "report" / "results.json") as f:
        assert r["results"] == json.load(f)
    assert r["report"] == str(tmp_path / "py" / "report")
    ev = sotbench.evaluate(r, sotbench.Dataset(tiny_root, "v1.0-synth-tiny"), split="all", categories=["Car", "Pedestrian"])
    assert ev.results["tables"] == r["results"]["tables"]
    # --resume over a finished folder gives the same bytes.
    again = sotbench.run(config, out=tmp_path / "py", resume=True, progress=False)
    assert read(again["predictions"]) == read(tmp_path / "cli" / "predictions.jsonl")


def test_threads_do_not_change_the_records(tiny_root, tmp_path):
    config = tiny_config(tiny_root, [{"name": "centroid"}, {"name": "p2p-style"}, {"name": "still"}])
    trackers = {"centroid": tiny_trackers.Centroid, "still": tiny_trackers.StandStill}
    one = sotbench.run(config, trackers=trackers, out=tmp_path / "one", threads=1, progress=False)
    two = sotbench.run(config, trackers=trackers, out=tmp_path / "two", threads=2, progress=False)
    assert read(one["predictions"]) == read(two["predictions"])


def test_kept_frames_stay_valid(tiny_root, tmp_path):
    tiny_trackers.KeepsFrames.kept = []
    r = sotbench.run(tiny_config(tiny_root, [{"name": "keeper"}], categories=["Car"]), trackers={"keeper": tiny_trackers.KeepsFrames},
                     out=tmp_path / "k", progress=False)
    assert r["failures"] == 0
    frames = [x for x in tiny_trackers.KeepsFrames.kept if isinstance(x, sotbench.Frame)]
    arrays = [x for x in tiny_trackers.KeepsFrames.kept if isinstance(x, np.ndarray)]
    assert len(frames) > 100 and arrays
    for f in frames:
        p = f.points
        assert p.shape == (len(f), 3) and np.isfinite(p).all() and len(f.source) == len(f)
        assert f.num_cues == int(f.source.sum())
    assert any(f.num_cues > 0 for f in frames) and any(f.num_cues == 0 for f in frames)
    assert all(np.isfinite(a).all() for a in arrays)
    tiny_trackers.KeepsFrames.kept = []


def tracked_tracklets(tiny_root, categories):
    """Tracklets with a frame after the first (a tracker is called on those only)."""
    with sotbench.Dataset(tiny_root, "v1.0-synth-tiny") as ds:
        return sum(len(t) > 1 for t in ds.tracklets(split="all", categories=categories))


def failures_of(out):
    with open(os.path.join(out, "failures.json")) as f:
        return json.load(f)


def test_a_tracker_that_raises_is_a_recorded_failure(tiny_root, tmp_path):
    r = sotbench.run(tiny_config(tiny_root, [{"name": "raiser"}, {"name": "kalman"}], categories=["Car"]),
                     trackers={"raiser": tiny_trackers.Raises}, out=tmp_path / "f", progress=False)
    assert r["failures"] == 2 * tracked_tracklets(tiny_root, ["Car"]) > 0
    text = json.dumps(failures_of(r["out"]))
    assert "Python tracker 'raiser': track(): ValueError: no box for you" in text
    with pytest.raises(sotbench.InputError, match="no box for you"):
        sotbench.run(tiny_config(tiny_root, [{"name": "raiser"}], categories=["Car"]), trackers={"raiser": tiny_trackers.Raises},
                     out=tmp_path / "strict", strict=True, progress=False)


@pytest.mark.parametrize("kind, text", [
    ("str", "returned a str"), ("none", "returned a NoneType"), ("nan", "not finite"), ("key", "unknown key 'size'"),
    ("both", "not exactly one"), ("short", "center of 2 numbers"), ("quat", "not a unit quaternion"),
])
def test_a_bad_reply_is_a_recorded_failure(tiny_root, tmp_path, kind, text):
    r = sotbench.run(tiny_config(tiny_root, [{"name": "bad", "params": {"kind": kind}}], categories=["Car"],
                                 variants=[{"label": "cues-off", "cues": False}]),
                     trackers={"bad": tiny_trackers.ReturnsNonsense}, out=tmp_path / kind, progress=False)
    assert r["failures"] == tracked_tracklets(tiny_root, ["Car"]) > 0
    assert text in json.dumps(failures_of(r["out"]))


def test_bad_tracker_arguments(tiny_root, tmp_path):
    config = tiny_config(tiny_root, [{"name": "mine"}], categories=["Car"])
    with pytest.raises(ValueError, match="already has"):
        sotbench.run(config, trackers={"kalman": tiny_trackers.StandStill}, out=tmp_path / "x")
    with pytest.raises(TypeError, match="class"):
        sotbench.run(config, trackers={"mine": 3}, out=tmp_path / "x")
    with pytest.raises(TypeError):
        sotbench.run(config, trackers=[tiny_trackers.StandStill], out=tmp_path / "x")
    with pytest.raises(TypeError):
        sotbench.run(config, trackers={1: tiny_trackers.StandStill}, out=tmp_path / "x")
    for bad in ("", "a/b", "x [y]", " mine"):
        with pytest.raises(ValueError, match="default label"):
            sotbench.run(config, trackers={bad: tiny_trackers.StandStill}, out=tmp_path / "x")
    with pytest.raises(sotbench.InputError, match="cannot be built.*no method init"):
        sotbench.run(config, trackers={"mine": object}, out=tmp_path / "x")
    assert not os.path.exists(tmp_path / "x")  # refused before the run folder is made
    with pytest.raises(sotbench.InputError, match="cannot be built.*TypeError"):
        sotbench.run(tiny_config(tiny_root, [{"name": "mine", "params": {"nonsense": 1}}]), trackers={"mine": tiny_trackers.Centroid},
                     out=tmp_path / "x")
    with pytest.raises(sotbench.InputError, match="params"):
        sotbench.run(tiny_config(tiny_root, [{"name": "mine", "params": [1]}]), trackers={"mine": tiny_trackers.Centroid},
                     out=tmp_path / "x")
    # Unregistered after each run, failed or not: the name is free again and unknown without the class.
    assert "mine" not in sotbench.trackers()
    with pytest.raises(sotbench.InputError, match="mine"):
        sotbench.run(config, out=tmp_path / "x")
    assert not os.path.exists(tmp_path / "x")


def test_bad_run_arguments(tiny_root, tmp_path):
    with pytest.raises(TypeError):
        sotbench.run(None)
    with pytest.raises(TypeError):
        sotbench.run(42)
    with pytest.raises(sotbench.InputError, match="missing.json"):
        sotbench.run(str(tmp_path / "missing.json"))
    config = tiny_config(tiny_root, [{"name": "kalman"}])
    with pytest.raises(sotbench.InputError, match="nonsense"):
        sotbench.run({**config, "nonsense": 1}, out=tmp_path / "x")
    with pytest.raises(sotbench.InputError, match="--shard"):
        sotbench.run(config, out=tmp_path / "x", shard="3/2")
    with pytest.raises(sotbench.InputError, match="--out"):
        sotbench.run(config, out=os.path.join(tiny_root, "runs"))
    with pytest.raises(ValueError):
        sotbench.run(config, out=tmp_path / "x", threads=-1)
    with pytest.raises(TypeError):
        sotbench.run({**config, "seed": float("nan")}, out=tmp_path / "x")
    with pytest.raises(TypeError):
        sotbench.run(config, out=tmp_path / "x", paper="ours")
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "other.txt").write_text("x")
    with pytest.raises(sotbench.InputError, match="full"):
        sotbench.run(config, out=tmp_path / "full", progress=False)
    assert os.listdir(tmp_path / "full") == ["other.txt"]


def test_keyboard_interrupt_stops_the_run_and_resume_finishes_it(tiny_root, tmp_path):
    config = tiny_config(tiny_root, [{"name": "centroid"}])
    whole = sotbench.run(config, trackers={"centroid": tiny_trackers.Centroid}, out=tmp_path / "whole", progress=False)
    tiny_trackers.InterruptsOnce.calls = 0
    with pytest.raises(KeyboardInterrupt, match="resume=True"):
        sotbench.run(config, trackers={"centroid": tiny_trackers.InterruptsOnce}, out=tmp_path / "cut", threads=2, progress=False)
    assert not os.path.exists(tmp_path / "cut" / "predictions.jsonl")
    assert "centroid" not in sotbench.trackers()
    resumed = sotbench.run(config, trackers={"centroid": tiny_trackers.InterruptsOnce}, out=tmp_path / "cut", resume=True,
                           progress=False)
    assert read(resumed["predictions"]) == read(whole["predictions"])


def test_ctrl_c_stops_a_run_with_keyboard_interrupt(tiny_root, tmp_path):
    import signal
    import subprocess
    import time
    config = write_json(tmp_path / "config.json", tiny_config(tiny_root, [{"name": "centroid"}]))
    script = ("import sotbench, tiny_trackers\n"
              "sotbench.run(%r, trackers={'centroid': tiny_trackers.SlowCentroid}, out=%r, threads=1, progress=False)\n"
              % (config, str(tmp_path / "cut")))
    child = subprocess.Popen([sys.executable, "-c", script], stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    parts = tmp_path / "cut" / "parts"
    while time.time() < deadline and not (parts.is_dir() and len(os.listdir(parts)) >= 2):
        time.sleep(0.05)
    child.send_signal(signal.SIGINT)
    _, err = child.communicate(timeout=60)
    assert child.returncode != 0 and "KeyboardInterrupt" in err and "resume=True" in err, err
    assert not os.path.exists(tmp_path / "cut" / "predictions.jsonl") and len(os.listdir(parts)) < 60  # stopped midway
    whole = sotbench.run(config, trackers={"centroid": tiny_trackers.Centroid}, out=tmp_path / "whole", progress=False)
    resumed = sotbench.run(config, trackers={"centroid": tiny_trackers.Centroid}, out=tmp_path / "cut", resume=True, progress=False)
    assert read(resumed["predictions"]) == read(whole["predictions"])


def test_one_run_at_a_time(tiny_root, tmp_path):
    r = sotbench.run(tiny_config(tiny_root, [{"name": "nested"}], categories=["Car"]), trackers={"nested": tiny_trackers.StartsARun},
                     out=tmp_path / "n", progress=False)
    assert r["failures"] > 0
    assert "another sotbench.run is in progress" in json.dumps(failures_of(r["out"]))

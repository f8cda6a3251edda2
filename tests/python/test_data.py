"""Dataset, Tracklets, Tracklet, Frame and Box against the command line and the devkit files."""
import gc
import json
import os
import pathlib

import numpy as np
import pytest

import sotbench
from conftest import TINY_VERSION, run_cli


def test_fingerprint_is_the_tracklets_command_json(binary, tiny_root, tiny, tmp_path):
    for split, categories in (("all", None), ("all", ["Car"]), ("val", ["Car", "Pedestrian"])):
        out = tmp_path / ("fp-%s-%d.json" % (split, len(categories or [])))
        args = ["tracklets", "--dataroot", tiny_root, "--version", TINY_VERSION, "--split", split, "--json", out]
        args += ["--categories", *(categories or ["all"])]
        run_cli(binary, *args)
        with open(out) as f:
            assert tiny.fingerprint(split=split, categories=categories) == json.load(f)
        assert tiny.tracklets(split=split, categories=categories).fingerprint() == json.load(open(out))


def test_tracklet_boxes_are_the_annotations_of_the_tables(tiny_root, tiny):
    with open(os.path.join(tiny_root, TINY_VERSION, "sample_annotation.json")) as f:
        annotations = {a["token"]: a for a in json.load(f)}
    tracklets = tiny.tracklets(split="all")
    assert len(tracklets) == tiny.fingerprint(split="all")["total"]["tracklets"]
    frames = 0
    for t in tracklets:
        boxes, rotations = t.boxes, t.rotations
        assert boxes.shape == (len(t), 7) and rotations.shape == (len(t), 4) and boxes.dtype == np.float64
        assert len(t.sample_tokens) == len(t) == len(t.timestamps) == len(t.num_lidar_pts)
        for i, token in enumerate(t.annotation_tokens):
            a = annotations[token]
            assert a["instance_token"] == t.instance_token
            assert a["sample_token"] == t.sample_tokens[i]
            assert list(boxes[i, :3]) == a["translation"]
            assert list(boxes[i, 3:6]) == a["size"]
            assert np.allclose(np.abs(rotations[i] @ np.array(a["rotation"])), 1.0, atol=1e-12)
            assert t.num_lidar_pts[i] == a["num_lidar_pts"]
        assert t.num_lidar_pts[0] >= 1  # the protocol's rule
        first = t.first_box
        assert first.category == t.category and first.tracklet == t.instance_token and first.sample == t.sample_tokens[0]
        assert first.box == t.box(0) and first.yaw == pytest.approx(boxes[0, 6], abs=0)
        frames += len(t)
    assert frames == tiny.fingerprint(split="all")["total"]["frames"]


def test_frame_points_are_the_scan_moved_to_the_global_frame(tiny):
    t = tiny.tracklets(split="all", categories=["Car"])[0]
    f = t.frame(1)
    raw = np.fromfile(f.lidar_path, dtype=np.float32).reshape(-1, 5)
    assert f.sensor_points.dtype == np.float32 and f.points.dtype == np.float32
    assert np.array_equal(f.sensor_points, raw[:, :3])
    assert np.array_equal(f.intensity, raw[:, 3])
    moved = (f.lidar2global[:3, :3] @ raw[:, :3].astype(np.float64).T).T + f.lidar2global[:3, 3]
    assert np.allclose(f.points_f64, moved, atol=1e-9)
    assert np.array_equal(f.points, f.points_f64.astype(np.float32))
    assert f.points.shape == (len(f), 3) and f.num_cues == 0 and not f.source.any()
    assert np.allclose(f.lidar2global, f.ego2global @ f.lidar2ego)
    assert f.sample_token == t.sample_tokens[1]
    assert [c.channel for c in f.cameras][:1] == ["CAM_FRONT"] and len(f.cameras) == 6
    c = f.cameras[0]
    assert c.intrinsic.shape == (3, 3) and c.width > 0 and c.height > 0 and os.path.exists(c.image_path)
    assert np.allclose(c.camera2global, c.ego2global @ c.sensor2ego)
    # The same keyframe by its sample token.
    g = tiny.frame(t.sample_tokens[1])
    assert np.array_equal(g.points, f.points) and g.lidar_token == f.lidar_token
    assert len(tiny.frame(t.sample_tokens[1], points=False)) == 0


def test_arrays_are_read_only(tiny):
    f = tiny.tracklets(split="all")[0].frame(0)
    for a in (f.points, f.points_f64, f.source, f.sensor_points, f.intensity):
        with pytest.raises(ValueError):
            a[0] = 1


def test_arrays_outlive_frame_tracklets_and_a_closed_dataset(tiny_root):
    ds = sotbench.Dataset(tiny_root, TINY_VERSION)
    tracklets = ds.tracklets(split="all")
    t = tracklets[0]
    frame = t.frame(0)
    points, points64, source, expected = frame.points, frame.points_f64, frame.source, frame.points.copy()
    boxes = t.boxes
    ds.close()
    assert ds.closed
    del frame, tracklets
    gc.collect()
    assert np.array_equal(points, expected) and np.array_equal(points64.astype(np.float32), expected) and len(source) == len(expected)
    assert boxes.shape[1] == 7 and t.boxes.shape == boxes.shape  # the tracklet keeps its own data
    with pytest.raises(ValueError, match="closed"):
        t.frame(0)
    with pytest.raises(ValueError, match="closed"):
        ds.tracklets()
    with pytest.raises(ValueError, match="closed"):
        ds.frame(t.sample_tokens[0])
    with pytest.raises(ValueError, match="closed"):
        _ = ds.version


def test_indexing(tiny):
    tracklets = tiny.tracklets(split="all", categories=["Car"])
    assert tracklets[-1].instance_token == list(tracklets)[-1].instance_token
    for bad in (len(tracklets), -len(tracklets) - 1):
        with pytest.raises(IndexError):
            tracklets[bad]
    t = tracklets[0]
    with pytest.raises(IndexError):
        t.frame(len(t))
    with pytest.raises(IndexError):
        t.box(-len(t) - 1)
    with pytest.raises(TypeError):
        tracklets["0"]


def test_bad_selections_are_input_errors_naming_the_option(tiny):
    with pytest.raises(sotbench.InputError, match="--split"):
        tiny.tracklets(split="nonsense")
    with pytest.raises(sotbench.InputError, match="--categories"):
        tiny.tracklets(categories=["Cat"])
    with pytest.raises(sotbench.InputError, match="--scenes.*scene-9999"):
        tiny.tracklets(scenes=["scene-9999"])
    with pytest.raises(TypeError):
        tiny.tracklets(categories="Car")
    with pytest.raises(sotbench.InputError, match="not a token"):
        tiny.frame("xyz")
    with pytest.raises(sotbench.InputError, match="no sample"):
        tiny.frame("0" * 31 + "1")
    assert issubclass(sotbench.InputError, ValueError)


def test_bad_datasets(tmp_path, tiny_root):
    with pytest.raises(sotbench.InputError, match="table folder not found"):
        sotbench.Dataset(str(tmp_path), "v1.0-nothing")
    bad = tmp_path / "v1.0-bad"
    bad.mkdir()
    for name in os.listdir(os.path.join(tiny_root, TINY_VERSION)):
        with open(os.path.join(tiny_root, TINY_VERSION, name), "rb") as src, open(bad / name, "wb") as dst:
            dst.write(src.read())
    with open(bad / "sample.json", "w") as f:
        f.write("[{\"token\": ")
    with pytest.raises(sotbench.InputError, match="sample.json"):
        sotbench.Dataset(str(tmp_path), "v1.0-bad")
    with pytest.raises(TypeError):
        sotbench.Dataset(None, TINY_VERSION)
    with pytest.raises(TypeError):
        sotbench.Dataset(tiny_root, None)
    with pytest.raises(ValueError):
        sotbench.Dataset(tiny_root, TINY_VERSION, threads=-1)
    # os.PathLike works like str.
    with sotbench.Dataset(pathlib.Path(tiny_root), TINY_VERSION) as ds:
        assert ds.version == TINY_VERSION


def test_box():
    b = sotbench.Box([1, 2, 3], [2, 4, 1.5], yaw=0.5)
    assert np.allclose(b.as_array(), [1, 2, 3, 2, 4, 1.5, 0.5])
    assert b.contains([1, 2, 3]) and not b.contains([10, 2, 3])
    c = sotbench.Box(b.center, b.wlh, rotation=b.rotation)
    assert c == b and "yaw=0.5000" in repr(c)
    for kwargs, text in (({}, "exactly one"), ({"yaw": 0.1, "rotation": [1, 0, 0, 0]}, "exactly one"),
                         ({"rotation": [2, 0, 0, 0]}, "unit quaternion"), ({"rotation": [1, 0, 0]}, "4 numbers"),
                         ({"yaw": float("nan")}, "finite")):
        with pytest.raises(ValueError, match=text):
            sotbench.Box([0, 0, 0], [1, 1, 1], **kwargs)
    with pytest.raises(ValueError, match="center"):
        sotbench.Box([0, 0], [1, 1, 1], yaw=0)
    with pytest.raises(ValueError, match="size"):
        sotbench.Box([0, 0, 0], [1, -1, 1], yaw=0)
    with pytest.raises(TypeError):
        sotbench.Box("abc", [1, 1, 1], yaw=0)
    with pytest.raises(TypeError):
        sotbench.Box(None, [1, 1, 1], yaw=0)

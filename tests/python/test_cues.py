"""sotbench.cues against `sotbench cues --export mvp` (the same bytes per keyframe)."""
import json
import os

import numpy as np
import pytest

import sotbench
from conftest import TINY_VERSION, run_cli, write_json


def exported(binary, root, *options):
    """{sample token: .npy bytes} of `sotbench cues --export mvp` over every keyframe."""
    run_cli(binary, "cues", "--dataroot", root, "--version", TINY_VERSION, "--split", "all", "--export", "mvp", *options)
    folder = os.path.join(root, "samples", "LIDAR_TOP_VIRTUAL")
    files = {name: open(os.path.join(folder, name), "rb").read() for name in os.listdir(folder)}
    assert files, "the command exported nothing"
    return files


def frames_of(ds):
    seen = {}
    for t in ds.tracklets(split="all"):
        for token in t.sample_tokens:
            seen.setdefault(token, None)
    return [ds.frame(token) for token in list(seen)[:12]]


@pytest.mark.parametrize("options, kwargs", [
    ((), {}),
    (("--lambda", "30", "--strategy", "1", "--association", "robust", "--resolution", "800x450"),
     {"lambda_": 30, "strategy": 1, "association": "robust", "resolution": "800x450"}),
    (("--masks", "oracle", "--strategy", "2"), {"masks": "oracle", "strategy": 2}),
    (("--masks", "files@800x450",), {"masks": "files@800x450"}),
    (("--masks", "files@800x450", "--resolution", "400x225"), {"masks": "files@800x450", "resolution": "400x225"}),
])
def test_cues_are_the_command_s_export(binary, tiny_copy, options, kwargs):
    files = exported(binary, tiny_copy, *options)
    with sotbench.Dataset(tiny_copy, TINY_VERSION) as ds:
        frames = frames_of(ds)
        assert frames
        for f in frames:
            c = sotbench.cues(f, **kwargs)
            name = os.path.basename(f.lidar_path) + ".pkl.npy"
            assert c.mvp_npy() == files[name], name
            virtual = np.load(os.path.join(tiny_copy, "samples", "LIDAR_TOP_VIRTUAL", name), allow_pickle=True).item()["virtual_points"]
            assert np.array_equal(virtual[:, :3], c.lidar_points.astype(np.float32))


def test_config_and_seed(binary, tiny_copy, tmp_path):
    config = {"lambda": 50, "seed": 7, "association": "median", "k": 3}
    files = exported(binary, tiny_copy, "--config", write_json(tmp_path / "cue.json", config))
    with sotbench.Dataset(tiny_copy, TINY_VERSION) as ds:
        f = frames_of(ds)[0]
        c = sotbench.cues(f, config=config)
        assert c.mvp_npy() == files[os.path.basename(f.lidar_path) + ".pkl.npy"]
        same = sotbench.cues(f, config={"lambda": 50, "association": "median", "k": 3}, seed=7)
        assert np.array_equal(same.points, c.points)
        other = sotbench.cues(f, config=config, seed=8)
        assert len(c) > 0 and not np.array_equal(other.points, c.points)


def test_cue_frame_and_provenance(tiny):
    f = frames_of(tiny)[0]
    c = sotbench.cues(f, lambda_=40)
    g = c.frame
    assert g.num_cues == len(c) > 0 and len(g) == len(f) + len(c)
    assert np.array_equal(g.source, np.r_[np.zeros(len(f), np.uint8), np.ones(len(c), np.uint8)])
    assert np.array_equal(g.points[len(f):], c.points.astype(np.float32))
    assert np.array_equal(g.points[:len(f)], f.points)
    assert c.camera.max() < len(f.cameras) and (c.depth > 0).all() and c.pixels.shape == (len(c), 2)
    per_mask = {}
    for cam, mask in zip(c.camera, c.mask):
        per_mask[(cam, mask)] = per_mask.get((cam, mask), 0) + 1
    assert sum(m["cues"] for m in c.masks) == len(c)
    for m in c.masks:
        assert per_mask.get((m["camera"], m["mask"]), 0) == m["cues"]
    with pytest.raises(ValueError, match="already holds cues"):
        sotbench.cues(g)


def test_bad_cue_arguments(tiny, tmp_path):
    f = frames_of(tiny)[0]
    for kwargs, text in (({"masks": "bogus"}, "masks"), ({"strategy": 7}, "strategy"), ({"lambda_": -1}, "lambda"),
                         ({"association": "closest"}, "association"), ({"resolution": "0x0"}, "resolution"),
                         ({"resolution": "wide"}, "resolution"), ({"config": {"lamda": 3}}, "lamda"),
                         ({"masks": "coco:" + str(tmp_path / "missing.json")}, "missing.json"),
                         ({"masks": "png:" + str(tmp_path / "nothing")}, "nothing"),
                         ({"masks": "files@"}, "expected files@WIDTHxHEIGHT"), ({"masks": "files@abc"}, "files@abc"),
                         ({"masks": "files@0x0"}, "files@0x0"), ({"masks": "files@640x360"}, "no such mask set folder"),
                         ({"masks": "files@800x450", "resolution": "1600x900"}, "larger than the mask set files@800x450")):
        with pytest.raises(sotbench.InputError, match=text):
            sotbench.cues(f, **kwargs)
    with pytest.raises(TypeError):
        sotbench.cues(None)
    with pytest.raises(TypeError):
        sotbench.cues(f, strategy="3")
    with pytest.raises(TypeError):
        sotbench.cues(f, config={"lambda": float("nan")})
    with pytest.raises(TypeError):
        sotbench.cues("frame")


def test_a_mask_of_the_wrong_size_names_the_file(tiny_copy):
    with sotbench.Dataset(tiny_copy, TINY_VERSION) as ds:
        f = frames_of(ds)[0]
        path = f.cameras[0].mask_path
        with open(path) as fh:
            text = fh.read()
        w, h = f.cameras[0].width, f.cameras[0].height
        assert ('"width": %d' % w) in text or ('"width":%d' % w) in text
        with open(path, "w") as fh:
            fh.write(text.replace('"width": %d' % w, '"width": %d' % (w + 1)).replace('"width":%d' % w, '"width":%d' % (w + 1)))
        with pytest.raises(sotbench.InputError, match=os.path.basename(path)):
            sotbench.cues(f)


def numpy_rewrite(folder, out):
    """Each file of `folder` loaded by numpy and saved again by np.save, as the release's generator writes them."""
    os.makedirs(out, exist_ok=True)
    for name in os.listdir(folder):
        d = np.load(os.path.join(folder, name), allow_pickle=True).item()
        release = {"virtual_points": np.asarray(d["virtual_points"], np.float32), "real_points": np.asarray(d["real_points"], np.float32),
                   "real_points_indice": np.asarray(d["real_points_indice"], np.int64)}
        with open(os.path.join(out, name), "wb") as f:  # np.save's own layout; the name keeps its .pkl.npy
            np.save(f, release, allow_pickle=True)
    return str(out)


def test_virtual_points_from_files_are_the_generated_cues(binary, tiny_copy, tmp_path):
    exported(binary, tiny_copy)
    rewritten = numpy_rewrite(os.path.join(tiny_copy, "samples", "LIDAR_TOP_VIRTUAL"), tmp_path / "numpy")
    with sotbench.Dataset(tiny_copy, TINY_VERSION) as ds:
        for f in frames_of(ds):
            generated = sotbench.cues(f)
            for source in ("mvp", "mvp:" + rewritten):
                c = sotbench.cues(f, virtual_points=source)
                assert not c.without_file
                assert np.array_equal(c.points, generated.points), source
                assert np.array_equal(c.lidar_points, generated.lidar_points), source
                assert (c.camera == -1).all()
                assert c.mvp_npy() == generated.mvp_npy(), source
        f = frames_of(ds)[0]
        for kwargs in ({"lambda_": 5}, {"masks": "oracle"}, {"association": "median"}, {"config": {"lambda": 5}}):
            with pytest.raises(sotbench.InputError, match="does not apply to virtual points read from files"):
                sotbench.cues(f, virtual_points="mvp", **kwargs)
        with pytest.raises(sotbench.InputError, match="applies to virtual points read from files only"):
            sotbench.cues(f, virtual_points_missing="none")
        with pytest.raises(sotbench.InputError, match="no virtual-point file for this scan"):
            sotbench.cues(f, virtual_points="mvp:" + str(tmp_path))
        none = sotbench.cues(f, virtual_points="mvp:" + str(tmp_path), virtual_points_missing="none")
        assert none.without_file and len(none) == 0
        for bad in (float("nan"), -0.1, 2.0):
            with pytest.raises(sotbench.InputError, match="virtual_points_min_score"):
                sotbench.cues(f, virtual_points="mvp", virtual_points_min_score=bad)
        with pytest.raises(sotbench.InputError, match="virtual_points_missing"):
            sotbench.cues(f, virtual_points="mvp", virtual_points_missing="skip")
        with pytest.raises(sotbench.InputError, match="expected generated, mvp or mvp:DIR"):
            sotbench.cues(f, virtual_points="MVP")
        for wrong in ({"virtual_points": 3}, {"virtual_points_min_score": "high"}, {"virtual_points_missing": 1}):
            with pytest.raises(TypeError):
                sotbench.cues(f, **wrong)


def test_a_python_tracker_on_files_tracks_as_on_generated_cues(binary, tiny_copy, tmp_path):
    import tiny_trackers
    from conftest import tiny_config
    exported(binary, tiny_copy)
    config = tiny_config(tiny_copy, [{"name": "centroid"}, {"name": "p2p-style"}],
                         variants=[{"label": "generated", "cues": True}, {"label": "files", "cues": True, "virtual_points": "mvp"}])
    r = sotbench.run(config, trackers={"centroid": tiny_trackers.Centroid}, out=tmp_path / "run", progress=False)
    assert r["failures"] == 0
    boxes = {}
    with open(r["predictions"]) as f:
        for line in f:
            rec = json.loads(line)
            key = (rec["tracker"], rec["tracklet_token"], rec["sample_token"])
            boxes.setdefault(rec["variant"], {})[key] = (rec["translation"], rec["rotation"], rec["num_points_with_cues"])
            if rec["variant"] == "files":
                assert rec["vars"]["virtual_points"] == "mvp" and rec["vars"]["masks"] == "-"
    assert len(boxes["generated"]) > 50
    assert boxes["files"] == boxes["generated"]

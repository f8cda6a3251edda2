#!/usr/bin/env python3
"""A tracker written in Python with PyTorch, run in process by sotbench beside p2p-lite.

    PYTHONPATH=build/python python3 src/python/examples/torch_tracker.py        # mini preset

The tracker is plumbing, not a method (it scores below keeping the first box: src/python/README.md,
"Speed"): it takes the points around the reference box (in the box's frame, above its lowest 30 %,
so the ground stays out), moves the box by the shift of their centroid since the last frame, and
stands still when that shift is shorter than STILL_M (most objects are parked). Everything per
frame is torch tensors, as in a learned tracker's data path; replace `estimate` with a model's
forward pass and the rest stays. It sees cue points like LiDAR points when the variant has cues on.

The run: Table I's categories on the mini preset's val split, cues off and on, with p2p-lite (its
cues-off and cues-on weights, results/weights/) in the same config; the C++ trackers run in
parallel, this one under the GIL. The reports go to runs/python-example/report.
"""
import argparse
import math
import sys

import torch

import sotbench

MIN_POINTS = 5
STILL_M = 0.5


def to_box_frame(points, center, yaw):
    """(N, 3) global points -> the box frame (x along the heading)."""
    c, s = math.cos(yaw), math.sin(yaw)
    rot = torch.tensor([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]], dtype=torch.float32)
    return (points - torch.as_tensor(center, dtype=torch.float32)) @ rot.T


class TorchCentroid:
    """The shift of the centroid of the points around the box, with a stand-still gate."""

    def __init__(self, margin_m=0.6, still_m=STILL_M):
        self.margin = margin_m
        self.still = still_m
        self.previous = None  # centroid (x, y, global) of the region around the last box, last frame

    def centroid(self, points, center, yaw, wlh):
        """Mean (x, y) of the points in the box grown by the margin, above its lowest fifth, or None."""
        local = to_box_frame(points, center, yaw)
        w, l, h = (float(v) for v in wlh)
        keep = ((local[:, 0].abs() <= l / 2 + self.margin) & (local[:, 1].abs() <= w / 2 + self.margin)
                & (local[:, 2] >= -0.3 * h) & (local[:, 2] <= h / 2))
        if int(keep.sum()) < MIN_POINTS:
            return None
        return points[keep, :2].double().mean(dim=0)

    def init(self, frame, first_box):
        self.previous = self.centroid(torch.from_numpy(frame.points), first_box.center, first_box.yaw, first_box.wlh)

    def estimate(self, points, reference):
        """The box's move (x, y, global) [m] from the last frame to this one, or None."""
        now = self.centroid(points, reference.center, reference.yaw, reference.wlh)
        if now is None or self.previous is None:
            return None, now
        return now - self.previous, now

    def track(self, frame, reference):
        points = torch.from_numpy(frame.points)
        move, now = self.estimate(points, reference)
        center = reference.center.copy()
        if move is not None and float(move.norm()) >= self.still:
            center[:2] += move.numpy()
            now = self.centroid(points, center, reference.yaw, reference.wlh)
        self.previous = now
        return {"center": center.tolist(), "yaw": reference.yaw, "fallback": move is None}


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--dataroot", default="data/synth-mini-seed0")
    p.add_argument("--version", default="v1.0-synth-mini")
    p.add_argument("--weights", default="results/weights", help="folder of the p2p-lite weights")
    p.add_argument("--out", default="runs/python-example")
    p.add_argument("--threads", type=int, default=0)
    a = p.parse_args(argv)
    torch.set_num_threads(1)  # one tracker call at a time holds the GIL; the C++ trackers use the cores
    config = {
        "about": "src/python/examples/torch_tracker.py: a PyTorch tracker written in Python beside p2p-lite",
        "dataset": {"dataroot": a.dataroot, "version": a.version},
        "split": "val",
        "categories": ["Car", "Pedestrian", "Truck", "Trailer", "Bus"],
        "trackers": [
            {"name": "torch-centroid"},
            {"name": "p2p-lite", "params": {"weights": a.weights + "/p2p-lite/weights.pt"}, "runs_with": ["cues-off"]},
            {"name": "p2p-lite", "label": "p2p-lite-cues", "params": {"weights": a.weights + "/p2p-lite-cues/weights.pt"},
             "runs_with": ["cues-on"]},
        ],
        "variants": [
            {"label": "cues-off", "cues": False},
            {"label": "cues-on", "cues": True, "masks": "files", "config": {"lambda": 120, "strategy": 3, "association": "nearest"}},
        ],
        "report": {"floors": True},
    }
    r = sotbench.run(config, trackers={"torch-centroid": TorchCentroid}, out=a.out, threads=a.threads)
    print("\nMean Success / Precision (Table I's categories, %s):" % a.dataroot)
    for row in sotbench.rows(r):
        if row["category"] == "Mean":
            print("  %-40s %6.2f / %6.2f" % (row["label"], row["success"], row["precision"]))
    print("reports:", r["report"])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

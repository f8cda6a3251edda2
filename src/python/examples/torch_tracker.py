#!/usr/bin/env python3
"""A tracker written in Python with PyTorch, run in process by sotbench beside p2p-lite.

    PYTHONPATH=build/python python3 src/python/examples/torch_tracker.py        # mini preset

The tracker is the smallest thing that tracks: in the reference box's frame it takes the points
around the box (above its lowest 30 %, so the ground stays out), moves the box to their centroid
minus the offset the first frame's centroid had from the first box, and stands still when that
move is shorter than STILL_M (most objects are parked). Everything per frame is torch tensors, as
in a learned tracker's data path; replace `estimate` with a model's forward pass and the rest
stays. It sees cue points like LiDAR points when the variant has cues on.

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
STILL_M = 0.25


def to_box_frame(points, center, yaw):
    """(N, 3) global points -> the box frame (x along the heading)."""
    c, s = math.cos(yaw), math.sin(yaw)
    rot = torch.tensor([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]], dtype=torch.float32)
    return (points - torch.as_tensor(center, dtype=torch.float32)) @ rot.T


class TorchCentroid:
    """Centroid of the points around the reference box, with a stand-still gate."""

    def __init__(self, margin_m=0.6):
        self.margin = margin_m
        self.offset = torch.zeros(2)

    def region(self, local, wlh):
        w, l, h = (float(v) for v in wlh)
        keep = ((local[:, 0].abs() <= l / 2 + self.margin) & (local[:, 1].abs() <= w / 2 + self.margin)
                & (local[:, 2] >= -0.2 * h) & (local[:, 2] <= h / 2))
        return local[keep]

    def init(self, frame, first_box):
        local = to_box_frame(torch.from_numpy(frame.points), first_box.center, first_box.yaw)
        inside = self.region(local, first_box.wlh)
        if len(inside) >= MIN_POINTS:
            self.offset = inside[:, :2].mean(dim=0)

    def estimate(self, local):
        """The box's move in its own frame (x, y) [m]."""
        return local[:, :2].mean(dim=0) - self.offset

    def track(self, frame, reference):
        local = to_box_frame(torch.from_numpy(frame.points), reference.center, reference.yaw)
        near = self.region(local, reference.wlh)
        if len(near) < MIN_POINTS:
            return {"center": reference.center.tolist(), "yaw": reference.yaw, "fallback": True}
        move = self.estimate(near)
        if float(move.norm()) < STILL_M:
            return {"center": reference.center.tolist(), "yaw": reference.yaw, "points_used": len(near)}
        c, s = math.cos(reference.yaw), math.sin(reference.yaw)
        dx, dy = float(move[0]), float(move[1])
        center = reference.center + [c * dx - s * dy, s * dx + c * dy, 0.0]
        return {"center": center.tolist(), "yaw": reference.yaw, "points_used": len(near)}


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
            {"name": "p2p-lite", "params": {"weights": a.weights + "/p2p-lite/weights.pt"}, "variants": ["cues-off"]},
            {"name": "p2p-lite", "label": "p2p-lite-cues", "params": {"weights": a.weights + "/p2p-lite-cues/weights.pt"},
             "variants": ["cues-on"]},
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

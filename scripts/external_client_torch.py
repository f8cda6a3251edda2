#!/usr/bin/env python3
"""A small PyTorch model as a tracker for sotbench's `external` tracker (protocol version 1,
src/trackers/external/PROTOCOL-external.md). Needs Debian's python3-torch; run with
{"command": ["python3", "scripts/external_client_torch.py"], "point_frame": "reference"}.

The point is the plumbing a real P2P / M2Track / MVCTrack client needs (hello, per-frame tensors
built from the float32 payload, a box back, per-point scores as a payload), not accuracy. The
model is a tiny PointNet: a shared MLP on each point (x, y, z scaled by the box size, and the
raw/cue flag), a max-pooled global feature, and a per-point score head. Its weights are fixed:
drawn from torch.manual_seed(0) at start. The box centre is the score-weighted centroid (a
softmax over the points near the reference box) of the points, minus the offset the same
centroid had from the first box's centre at init: a convex combination of nearby points, so the
box stays sane whatever the weights. z and yaw are the reference box's. Too few points: the
reference box, flagged as a fallback.

It asks for point_frame "reference": every box and point of a message is then in the reference
box's frame (the first box's at init), so the reference box is at the origin with yaw 0.
"""
import json
import struct
import sys

MIN_POINTS = 3
MARGIN_M = 1.0
torch = None  # imported after the hello is checked (the import takes seconds)


def make_model():
    """The tiny PointNet with weights drawn from seed 0."""

    class TinyPointNet(torch.nn.Module):
        def __init__(self):
            super().__init__()
            self.point_mlp = torch.nn.Sequential(
                torch.nn.Linear(4, 32), torch.nn.ReLU(), torch.nn.Linear(32, 64), torch.nn.ReLU())
            self.score_head = torch.nn.Linear(128, 1)

        def forward(self, points):
            """points: N x 4 (x/l, y/w, z/h, flag) -> N logits."""
            features = self.point_mlp(points)
            pooled = features.max(dim=0, keepdim=True).values.expand_as(features)
            return self.score_head(torch.cat([features, pooled], dim=1)).squeeze(1)

    torch.manual_seed(0)
    torch.set_num_threads(1)
    return TinyPointNet().eval()


def read_message(stdin):
    line = stdin.readline()
    if not line:
        return None, b""
    header = json.loads(line)
    return header, stdin.read(header.get("payload_bytes", 0))


def write_message(stdout, header, payload=b""):
    stdout.write(json.dumps(header, allow_nan=False).encode("utf-8") + b"\n" + payload)
    stdout.flush()


class TorchTracker:
    def __init__(self, model):
        self.model = model
        self.offset = torch.zeros(2)

    def weighted_centroid(self, box, payload):
        """Score-weighted centroid (x, y) of the points near `box` (reference frame, at the
        origin), the scores of every point sent (0..1, 0 outside the region), and the count."""
        points = torch.tensor(list(struct.iter_unpack("<4f", payload)), dtype=torch.float32).reshape(-1, 4)
        w, l, h = box["size"]
        c = torch.tensor(box["center"], dtype=torch.float32)
        local = points[:, :3] - c
        near = ((local[:, 0].abs() <= l / 2 + MARGIN_M) & (local[:, 1].abs() <= w / 2 + MARGIN_M)
                & (local[:, 2] >= -0.3 * h) & (local[:, 2] <= h / 2))
        scores = torch.zeros(points.shape[0])
        count = int(near.sum())
        if count < MIN_POINTS:
            return None, scores, count
        scale = torch.tensor([l, w, h], dtype=torch.float32)
        features = torch.cat([local[near] / scale, points[near, 3:4]], dim=1)
        with torch.no_grad():
            weights = torch.softmax(self.model(features), dim=0)
        scores[near] = weights / weights.max()
        return (weights.unsqueeze(1) * points[near, :2]).sum(dim=0), scores, count

    def init(self, box, payload):
        centroid, _, _ = self.weighted_centroid(box, payload)
        if centroid is not None:
            self.offset = centroid - torch.tensor(box["center"][:2], dtype=torch.float32)

    def track(self, reference, payload):
        centroid, scores, count = self.weighted_centroid(reference, payload)
        center = list(reference["center"])
        if centroid is not None:
            center[0], center[1] = [float(v) for v in centroid - self.offset]
        return center, scores, count


def main():
    global torch
    model = None
    stdin, stdout = sys.stdin.buffer, sys.stdout.buffer
    tracker = None
    while True:
        header, payload = read_message(stdin)
        if header is None or header["type"] == "bye":
            return 0
        kind = header["type"]
        if kind == "hello":
            if header.get("point_frame") != "reference":
                write_message(stdout, {"type": "error", "message": "external_client_torch.py needs \"point_frame\": \"reference\""})
                return 1
            import torch as torch_module
            torch = torch_module
            model = make_model()
            write_message(stdout, {"type": "hello", "protocol": 1, "name": "tiny-pointnet-torch"})
        elif kind == "init":
            tracker = TorchTracker(model)
            tracker.init(header["box"], payload)
            write_message(stdout, {"type": "ready", "seq": header["seq"]})
        elif kind == "track":
            center, scores, count = tracker.track(header["reference"], payload)
            score_bytes = struct.pack("<%df" % scores.shape[0], *scores.tolist())
            write_message(stdout, {"type": "box", "seq": header["seq"], "center": center, "yaw": header["reference"]["yaw"],
                                   "fallback": count < MIN_POINTS, "payload_bytes": len(score_bytes)}, score_bytes)
        elif kind == "end":
            tracker = None
        else:
            write_message(stdout, {"type": "error", "message": "unknown message type " + repr(kind)})
            return 1


if __name__ == "__main__":
    sys.exit(main())

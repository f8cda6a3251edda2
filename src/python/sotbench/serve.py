"""Serve a Python tracker class over sotbench's `external` protocol (version 1).

    python3 -m sotbench.serve MODULE:CLASS ['{"kwarg": value}']

runs the class exactly as `sotbench.run(config, trackers={...})` runs it in process: a fresh
instance per tracklet, init(frame, first_box), then track(frame, reference_box) -> Box or dict.
So one tracker class can be run either way, and the two give the same records. The frame it is
given here has what the protocol sends: points (float32 (N, 3), global frame), source, the tokens,
the timestamp and the LiDAR poses. The protocol: src/trackers/external/PROTOCOL-external.md.

In the config: {"name": "external", "label": "mine", "params": {"command": ["python3", "-m",
"sotbench.serve", "my_module:MyTracker"]}} (with PYTHONPATH reaching both packages).
"""
import importlib
import json
import math
import sys

import numpy as np

from ._sotbench import Box


def _pose(p):
    """4 x 4 matrix of {"translation": [...], "rotation": [w, x, y, z]}."""
    w, x, y, z = p["rotation"]
    m = np.eye(4)
    m[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                 [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                 [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    m[:3, 3] = p["translation"]
    return m


class ProtocolFrame:
    """What a tracker reads of a frame, from the protocol's message."""

    def __init__(self, header, payload):
        f = header["frame"]
        a = np.frombuffer(payload, dtype="<f4").reshape(-1, 4)
        self.points = a[:, :3]
        self.source = a[:, 3].astype(np.uint8)
        self.sample_token = f["sample"]
        self.lidar_token = f["lidar"]
        self.timestamp = f["timestamp"]
        self.lidar2ego = _pose(f["lidar2ego"])
        self.ego2global = _pose(f["ego2global"])
        self.num_points = len(a)
        self.num_cues = int(self.source.sum())

    def __len__(self):
        return self.num_points


class ProtocolFirstBox:
    """The first box as init() is given it (the same fields as sotbench.FirstBox)."""

    def __init__(self, header):
        self.box = _box(header["box"])
        self.tracklet = header["tracklet"]
        self.category = header["category"]
        self.sample = header["frame"]["sample"]
        self.center, self.wlh, self.rotation, self.yaw = self.box.center, self.box.wlh, self.box.rotation, self.box.yaw


def _box(j):
    return Box(j["center"], j["size"], rotation=j["rotation"])


def _reply(seq, result):
    if isinstance(result, Box):
        return {"type": "box", "seq": seq, "center": [float(v) for v in result.center],
                "rotation": [float(v) for v in result.rotation]}
    if isinstance(result, dict):
        out = {"type": "box", "seq": seq}
        for k, v in result.items():
            if k in ("center", "rotation"):
                out[k] = [float(x) for x in v]
            elif k == "yaw":
                out[k] = float(v)
            elif k == "fallback":
                out[k] = bool(v)
            elif k == "points_used":
                out[k] = int(v)
            else:
                raise ValueError("track() returned an unknown key %r (center, yaw or rotation, fallback, points_used)" % k)
        return out
    raise TypeError("track() returned a %s (a sotbench.Box or a dict expected)" % type(result).__name__)


def serve(cls, kwargs=None, stdin=None, stdout=None):
    """Answers the protocol's messages on stdin / stdout with instances of `cls`."""
    stdin = stdin or sys.stdin.buffer
    stdout = stdout or sys.stdout.buffer
    kwargs = kwargs or {}

    def send(header):
        stdout.write(json.dumps(header, allow_nan=False).encode("utf-8") + b"\n")
        stdout.flush()

    tracker = None
    while True:
        line = stdin.readline()
        if not line:
            return
        header = json.loads(line)
        n = header.get("payload_bytes", 0)
        payload = stdin.read(n) if n else b""
        kind = header["type"]
        try:
            if kind == "hello":
                send({"type": "hello", "protocol": 1, "name": getattr(cls, "__qualname__", "python")[:256]})
            elif kind == "init":
                tracker = cls(**kwargs)
                tracker.init(ProtocolFrame(header, payload), ProtocolFirstBox(header))
                send({"type": "ready", "seq": header["seq"]})
            elif kind == "track":
                result = tracker.track(ProtocolFrame(header, payload), _box(header["reference"]))
                reply = _reply(header["seq"], result)
                for v in reply.get("center", []) + reply.get("rotation", []) + [reply.get("yaw", 0.0)]:
                    if not math.isfinite(v):
                        raise ValueError("track() returned a box that is not finite")
                send(reply)
            elif kind == "end":
                tracker = None
            elif kind == "bye":
                return
        except Exception as e:  # the protocol's error message, then sotbench stops this tracker
            send({"type": "error", "message": "%s: %s" % (type(e).__name__, e)})
            return


def main(argv):
    if len(argv) not in (2, 3) or ":" not in argv[1]:
        sys.stderr.write("usage: python3 -m sotbench.serve MODULE:CLASS ['{json kwargs}']\n")
        return 2
    module, _, name = argv[1].partition(":")
    cls = getattr(importlib.import_module(module), name)
    kwargs = json.loads(argv[2]) if len(argv) == 3 else {}
    serve(cls, kwargs)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

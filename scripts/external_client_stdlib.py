#!/usr/bin/env python3
"""A centroid tracker for sotbench's `external` tracker, Python standard library only.

Protocol: src/trackers/external/PROTOCOL-external.md (version 1). Run by sotbench, e.g. with the
tracker parameters {"command": ["python3", "scripts/external_client_stdlib.py"]}.

The tracker: at init it notes where the first box's points lie relative to the box centre (the
offset of their centroid, in the box frame). On each frame it takes the points around the
reference box (the box grown by MARGIN_M metres, above its lowest fifth, so ground points stay
out), moves the centre to their centroid minus that offset (x and y; z and yaw are the reference
box's), and repeats once inside the box enlarged by 25 %. Fewer than MIN_POINTS points: it keeps
the reference box and says so (fallback). It works in whatever frame sotbench sends (global or the
reference box's), since every box and point of a message is in the same frame.

A constant-velocity prediction before the centroid step did worse on the generated data (sparse
points: the noisy steps get extrapolated), so there is none; see src/trackers/external/README.md.
"""
import json
import math
import struct
import sys

MIN_POINTS = 3
MARGIN_M = 0.5


def read_message(stdin):
    line = stdin.readline()
    if not line:
        return None, b""
    header = json.loads(line)
    payload = stdin.read(header.get("payload_bytes", 0))
    return header, payload


def write_message(stdout, header):
    stdout.write(json.dumps(header, allow_nan=False).encode("utf-8") + b"\n")
    stdout.flush()


def points_of(payload):
    """(x, y, z, source flag) tuples from the float32 little-endian payload."""
    return list(struct.iter_unpack("<4f", payload))


def to_box_frame(box, p):
    """Point p (x, y, z) in the frame of an upright box with centre c and heading yaw."""
    c, yaw = box["center"], box["yaw"]
    dx, dy = p[0] - c[0], p[1] - c[1]
    cs, sn = math.cos(yaw), math.sin(yaw)
    return (cs * dx + sn * dy, -sn * dx + cs * dy, p[2] - c[2])


def in_region(box, p, grow_m, scale):
    """Inside the box scaled by `scale` and grown by grow_m on x and y, above its lowest fifth."""
    w, l, h = box["size"]
    x, y, z = to_box_frame(box, p)
    return (abs(x) <= scale * l / 2 + grow_m and abs(y) <= scale * w / 2 + grow_m
            and -0.3 * h <= z <= scale * h / 2)


def centroid(points):
    n = len(points)
    return (sum(p[0] for p in points) / n, sum(p[1] for p in points) / n)


class CentroidTracker:
    def __init__(self):
        self.offset = (0.0, 0.0)  # centroid - centre, box frame (x along the length)

    def init(self, box, points):
        inside = [p for p in points if in_region(box, p, 0.0, 1.0)]
        if len(inside) >= MIN_POINTS:
            cx, cy = centroid(inside)
            lx, ly, _ = to_box_frame(box, (cx, cy, box["center"][2]))
            self.offset = (lx, ly)

    def track(self, reference, points):
        box = {"center": list(reference["center"]), "size": reference["size"], "yaw": reference["yaw"]}
        used = 0
        for grow, scale in ((MARGIN_M, 1.0), (0.0, 1.25)):
            near = [p for p in points if in_region(box, p, grow, scale)]
            if len(near) < MIN_POINTS:
                break
            cx, cy = centroid(near)
            cs, sn = math.cos(box["yaw"]), math.sin(box["yaw"])
            ox, oy = self.offset
            box["center"][0] = cx - (cs * ox - sn * oy)
            box["center"][1] = cy - (sn * ox + cs * oy)
            used = len(near)
        return box, used


def main():
    stdin, stdout = sys.stdin.buffer, sys.stdout.buffer
    tracker = None
    while True:
        header, payload = read_message(stdin)
        if header is None or header["type"] == "bye":
            return 0
        kind = header["type"]
        if kind == "hello":
            write_message(stdout, {"type": "hello", "protocol": 1, "name": "centroid-stdlib"})
        elif kind == "init":
            tracker = CentroidTracker()
            tracker.init(header["box"], points_of(payload))
            write_message(stdout, {"type": "ready", "seq": header["seq"]})
        elif kind == "track":
            box, used = tracker.track(header["reference"], points_of(payload))
            write_message(stdout, {"type": "box", "seq": header["seq"], "center": box["center"], "yaw": box["yaw"],
                                   "fallback": used == 0, "points_used": used})
        elif kind == "end":
            tracker = None
        else:
            write_message(stdout, {"type": "error", "message": "unknown message type " + repr(kind)})
            return 1


if __name__ == "__main__":
    sys.exit(main())

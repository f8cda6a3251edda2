"""Trackers written in Python for the tests and the speed measurement (src/python/README.md)."""
import numpy as np

import sotbench


class StandStill:
    """Does nothing: the reference box back (the floor's behaviour)."""

    def init(self, frame, first_box):
        pass

    def track(self, frame, reference):
        return reference


class Centroid:
    """Moves the box to the centroid of the points around it (float32 arithmetic, as sent)."""

    def __init__(self, margin=0.5):
        self.margin = np.float32(margin)

    def init(self, frame, first_box):
        self.category = first_box.category

    def track(self, frame, reference):
        p = frame.points
        c = reference.center.astype(np.float32)
        half = reference.wlh.astype(np.float32) * np.float32(0.5) + self.margin
        r = float(max(half[0], half[1]))
        near = p[(np.abs(p[:, 0] - c[0]) <= r) & (np.abs(p[:, 1] - c[1]) <= r) & (p[:, 2] > c[2] - half[2] * np.float32(0.6))]
        if len(near) < 3:
            return {"center": reference.center.tolist(), "yaw": reference.yaw, "fallback": True}
        m = near.mean(axis=0, dtype=np.float64)
        return {"center": [float(m[0]), float(m[1]), float(reference.center[2])], "yaw": reference.yaw,
                "points_used": int(len(near))}


class KeepsFrames:
    """Keeps every frame it is given (the frames must stay valid after the call)."""

    kept = []

    def init(self, frame, first_box):
        KeepsFrames.kept.append(frame)

    def track(self, frame, reference):
        KeepsFrames.kept.append(frame)
        KeepsFrames.kept.append(frame.points)
        return sotbench.Box(reference.center, reference.wlh, rotation=reference.rotation)


class Raises:
    def init(self, frame, first_box):
        pass

    def track(self, frame, reference):
        raise ValueError("no box\nfor you")


class ReturnsNonsense:
    def __init__(self, kind="str"):
        self.kind = kind

    def init(self, frame, first_box):
        pass

    def track(self, frame, reference):
        return {"str": "box", "nan": {"center": [float("nan"), 0.0, 0.0], "yaw": 0.0},
                "key": {"center": [0.0, 0.0, 0.0], "yaw": 0.0, "size": [1, 1, 1]},
                "both": {"center": [0.0, 0.0, 0.0], "yaw": 0.0, "rotation": [1, 0, 0, 0]},
                "short": {"center": [0.0, 0.0], "yaw": 0.0},
                "quat": {"center": [0.0, 0.0, 0.0], "rotation": [2, 0, 0, 0]},
                "none": None}[self.kind]


class InterruptsOnce(Centroid):
    """Centroid, but the `after`-th track() call of the process raises KeyboardInterrupt once."""

    calls = 0
    after = 40

    def track(self, frame, reference):
        InterruptsOnce.calls += 1
        if InterruptsOnce.calls == InterruptsOnce.after:
            raise KeyboardInterrupt("stop here")
        return super().track(frame, reference)


class SlowCentroid(Centroid):
    """Centroid, 20 ms per frame (for Ctrl-C during a run)."""

    def track(self, frame, reference):
        import time
        time.sleep(0.02)
        return super().track(frame, reference)


class StartsARun(StandStill):
    """Starts a run from inside track() (refused: one run at a time)."""

    def track(self, frame, reference):
        sotbench.run({"trackers": []})
        return reference

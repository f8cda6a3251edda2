#!/usr/bin/env python3
"""Whole-run speed of the Python module (src/python/README.md, "Speed"):

1. a do-nothing tracker written in Python (tests/python/tiny_trackers.py: StandStill), run in
   process by sotbench.run and through the `external` protocol (python3 -m sotbench.serve): tracked
   frames per second of the runner's tracking loop (the run's own `seconds`), cues off;
2. sotbench.evaluate + write_reports against `sotbench eval` on the same predictions (wall time of
   each, the dataset's loading included, median of --repeat).

    PYTHONPATH=build/python:tests/python python3 tests/benchmarks/bench_python.py \\
        --dataroot data/synth-mini-seed0 --version v1.0-synth-mini --binary build/src/cli/sotbench
"""
import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import sotbench

CATEGORIES = ["Car", "Pedestrian", "Truck", "Trailer", "Bus"]


def config(a, tracker):
    return {"dataset": {"dataroot": a.dataroot, "version": a.version}, "split": "val", "categories": CATEGORIES,
            "trackers": [tracker], "variants": [{"label": "cues-off", "cues": False}]}


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--dataroot", required=True)
    p.add_argument("--version", required=True)
    p.add_argument("--binary", required=True, help="the sotbench program")
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--repeat", type=int, default=3)
    a = p.parse_args(argv)
    import tiny_trackers  # tests/python, on PYTHONPATH

    work = tempfile.mkdtemp(prefix="bench-python-")
    try:
        rows = []
        for name, tracker, trackers in (
                ("in process", {"name": "still"}, {"still": tiny_trackers.StandStill}),
                ("external", {"name": "external", "label": "still",
                              "params": {"command": [sys.executable, "-m", "sotbench.serve", "tiny_trackers:StandStill"]}}, None)):
            times = []
            for i in range(a.repeat):
                out = os.path.join(work, "%s-%d" % (name.replace(" ", "-"), i))
                r = sotbench.run(config(a, tracker), trackers=trackers, out=out, threads=a.threads, progress=False)
                times.append(r["seconds"])
                frames = r["frames"]
            rows.append((name, frames, statistics.median(times)))
        print("do-nothing Python tracker, %s %s val, Table I categories, cues off, %d thread(s), median of %d:" %
              (a.dataroot, a.version, a.threads, a.repeat))
        for name, frames, seconds in rows:
            print("  %-10s %7d frames in %7.3f s: %9.0f frames/s" % (name, frames, seconds, frames / seconds))
        print("  in process / external: %.1fx" % ((rows[0][1] / rows[0][2]) / (rows[1][1] / rows[1][2])))

        predictions = os.path.join(work, "in-process-0", "predictions.jsonl")
        cli, py = [], []
        for i in range(a.repeat):
            start = time.perf_counter()
            subprocess.run([a.binary, "eval", "--dataroot", a.dataroot, "--version", a.version, "--predictions", predictions,
                            "--out", os.path.join(work, "eval-cli"), "--threads", str(a.threads)], check=True, capture_output=True)
            cli.append(time.perf_counter() - start)
            start = time.perf_counter()
            with sotbench.Dataset(a.dataroot, a.version, threads=a.threads) as ds:
                ev = sotbench.evaluate(predictions, ds, threads=a.threads)
                ev.write_reports(os.path.join(work, "eval-py"))
            py.append(time.perf_counter() - start)
        c, q = statistics.median(cli), statistics.median(py)
        print("evaluate + write_reports: Python %.3f s, `sotbench eval` %.3f s (Python / CLI %.2f)" % (q, c, q / c))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

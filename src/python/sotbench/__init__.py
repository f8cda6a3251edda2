"""sotbench from Python: the C++ harness for 3D single-object tracking on nuScenes, in process.

    import sotbench
    ds = sotbench.Dataset("data/synth-mini-seed0", "v1.0-synth-mini")
    tracklets = ds.tracklets(split="val", categories=["Car"])
    frame = tracklets[0].frame(1)            # frame.points: float32 (N, 3), global frame
    cues = sotbench.cues(frame, lambda_=120)  # the MVCP virtual cues, as `sotbench cues`
    ev = sotbench.evaluate("runs/x/predictions.jsonl", ds)   # ev.results == results.json
    out = sotbench.run("configs/experiments/x.json", trackers={"mine": MyTracker})

Every function is the command line's code (the numbers and bytes are the same), and every error
the command line reports is a sotbench.InputError (a ValueError) with the same one-line message.
The module's reference: src/python/README.md; `help(sotbench.run)` etc.
"""
from ._sotbench import (  # noqa: F401
    Box,
    Camera,
    Cues,
    Dataset,
    Evaluation,
    FirstBox,
    Frame,
    InputError,
    TrackerError,
    Tracklet,
    Tracklets,
    cues,
    evaluate,
    learned_trackers_status,
    run,
    trackers,
)

__all__ = [
    "Box", "Camera", "Cues", "Dataset", "Evaluation", "FirstBox", "Frame", "InputError", "TrackerError",
    "Tracklet", "Tracklets", "cues", "evaluate", "learned_trackers_status", "run", "trackers", "rows", "dataframe", "write_reports",
]


def write_reports(evaluation, out, plots=True):
    """The report files of an Evaluation into out, as `sotbench eval --out` writes them (report.md,
    tables.tex, results.csv, tracklets.csv, drift.csv, results.json, the PNG curves; the folder is
    replaced whole and must be new, empty or hold earlier reports). Returns the paths."""
    if not isinstance(evaluation, Evaluation):
        raise TypeError("write_reports: expected a sotbench.Evaluation (from sotbench.evaluate)")
    return evaluation.write_reports(out, plots=plots)


def rows(evaluation_or_results, table="main"):
    """The cells of one table of an evaluation as flat dicts, one per row and category (and "Mean"):
    table, label, tracker, variant, bucket, floor, category, success, precision, frames.

    Accepts an Evaluation, a results.json dict, or a run() result. `table` is a table id of
    results.json ("main", "range", "density", ..., or None for every table).
    """
    results = _results_of(evaluation_or_results)
    out = []
    for t in results["tables"]:
        if table is not None and t["id"] != table:
            continue
        for r in t["rows"]:
            for category, cell in r["cells"].items():
                out.append({
                    "table": t["id"], "label": r["label"], "tracker": r.get("tracker", ""),
                    "variant": r.get("variant", ""), "bucket": r.get("bucket", ""),
                    "floor": r.get("kind") == "floor", "category": category,
                    "success": cell.get("success"), "precision": cell.get("precision"),
                    "frames": cell.get("frames"),
                })
    return out


def dataframe(evaluation_or_results, table="main"):
    """rows() as a pandas DataFrame (pandas is needed for this function only)."""
    try:
        import pandas
    except ImportError as e:  # pragma: no cover - depends on the machine
        raise ImportError("sotbench.dataframe needs pandas; sotbench.rows() gives the same rows as dicts") from e
    return pandas.DataFrame(rows(evaluation_or_results, table))


def _results_of(x):
    if isinstance(x, Evaluation):
        return x.results
    if isinstance(x, dict) and "tables" in x:
        return x
    if isinstance(x, dict) and x.get("results") is not None:
        return x["results"]
    raise TypeError("expected an Evaluation, a results.json dict or an evaluated run() result")

"""scripts/claims.py on hand-made reports: the verdicts follow the rule of its help text, the
differences and their paired SEs are the hand-computed ones, and every malformed report is one
error line naming the file and exit code 2.

    python3 -m pytest -q tests/scripts      (ctest: scripts.claims)

A hand-made experiment RESULTS/<name>/ has a results.json with a "main" and a "range" table and
the per-tracklet scores as the engine writes them: tracklets.csv.gz (comment lines, the header,
numbers with 10 significant digits, rows in no particular order), or tracklets.csv, or the
"tracklets" list of an older results.json.

SE arithmetic used below (Reports.paired_se): SE = sqrt(n / (n - 1) * sum (w_i (d_i - D))^2) / sum w_i.
With two tracklets of equal frames that is |d_1 - d_2| / 2.
"""
import csv
import gzip
import importlib.util
import io
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

SOURCE = Path(os.environ.get("SOTBENCH_SOURCE_ROOT") or Path(__file__).resolve().parents[2])
CLAIMS = SOURCE / "scripts" / "claims.py"
HEADER = "tracker,variant,tracklet_token,category,scene,initial_range_m,frames,success,precision"

OFF, ON = "p2p-lite [cues-off]", "p2p-lite-cues [cues-on]"
S800, S1600 = "p2p-lite-cues [cues-800x450]", "p2p-lite-cues [cues-1600x900]"
FILES, ORACLE = "p2p-lite-cues [cues-mask-files]", "p2p-lite-cues [cues-oracle-masks]"


def run(*args):
    return subprocess.run([sys.executable, str(CLAIMS), *map(str, args)], capture_output=True, text=True, timeout=120)


def run_of(label):
    tracker, _, variant = label.rpartition(" [")
    return tracker, variant.rstrip("]")


def results_json(cells, categories=("Car",), tracklets=None, range_edges=(30.0,)):
    """A results.json object as the engine writes it (each row names its tracker and variant; the
    config names the range edges). cells: (label, bucket, category, success, precision); a bucket
    puts the row in the "range" table. tracklets: (label, token, category, initial range, frames,
    success, precision), the old "tracklets" list."""
    tables = {"main": [], "range": []}
    rows = {}
    for label, bucket, category, success, precision in cells:
        if (label, bucket) not in rows:
            tracker, variant = run_of(label)
            rows[label, bucket] = {"kind": "ours", "label": label, "tracker": tracker, "variant": variant, "bucket": bucket, "cells": {}}
            tables["range" if bucket else "main"].append(rows[label, bucket])
        rows[label, bucket]["cells"][category] = {"success": success, "precision": precision}
    doc = {"config": {"range_edges_m": list(range_edges)}, "categories": [{"category": c} for c in categories],
           "tables": [{"id": t, "rows": r} for t, r in tables.items()]}
    if tracklets is not None:
        doc["tracklets"] = [{"tracker": run_of(label)[0], "variant": run_of(label)[1], "tracklet_token": token,
                             "category": category, "scene": "scene-0001", "initial_range_m": rng, "frames": frames,
                             "success": success, "precision": precision}
                            for label, token, category, rng, frames, success, precision in tracklets]
    return doc


def tracklets_csv(tracklets):
    """The engine's tracklets.csv text: comments, header, rows (reversed: the order is not fixed),
    numbers as %.10g, a scene name that needs CSV quoting."""
    out = io.StringIO()
    out.write("# OPE evaluation by sotbench eval; lines starting with # are the protocol fingerprint\n# dataset: hand-made\n")
    out.write(HEADER + "\n")
    w = csv.writer(out, lineterminator="\n")
    num = lambda v: "" if v is None else "%.10g" % v
    for label, token, category, rng, frames, success, precision in reversed(tracklets):
        w.writerow([*run_of(label), token, category, 'scene "1", north', num(rng), frames, num(success), num(precision)])
    return out.getvalue()


def experiment(root, name, cells, categories=("Car",), tracklets=None, form="gz", range_edges=(30.0,)):
    """Writes root/name/results.json and the per-tracklet scores in `form`: "gz"
    (tracklets.csv.gz), "csv" (tracklets.csv) or "json" (results.json's list)."""
    folder = root / name
    folder.mkdir(parents=True, exist_ok=True)
    doc = results_json(cells, categories, tracklets if form == "json" else None, range_edges)
    (folder / "results.json").write_text(json.dumps(doc))
    if tracklets is not None and form == "gz":
        (folder / "tracklets.csv.gz").write_bytes(gzip.compress(tracklets_csv(tracklets).encode()))
    if tracklets is not None and form == "csv":
        (folder / "tracklets.csv").write_text(tracklets_csv(tracklets))
    return folder


def row(output, claim):
    """The output line of the claim whose text contains `claim`."""
    lines = [line for line in output.splitlines() if claim in line]
    assert len(lines) == 1, output
    return lines[0]


def ok(root):
    r = run(root)
    assert r.returncode == 0, r.stderr
    assert r.stderr == ""
    return r.stdout


# Table V: two Car tracklets of 10 and 30 frames. 1600x900 scores 20 and 40 (pooled (200 + 1200) /
# 40 = 35), 800x450 19 and 38 (pooled (190 + 1140) / 40 = 33.25): D = -1.75, d = (-1, -2),
# d - D = (0.75, -0.25), SE = sqrt(2 * ((10 * 0.75)^2 + (30 * 0.25)^2)) / 40 = sqrt(225) / 40 = 0.375.
TABLE5_CELLS = [(S800, "", "Mean", 33.25, 30), (S1600, "", "Mean", 35, 31)]
TABLE5_TRACKLETS = [(S800, "t1", "Car", 10.0, 10, 19.0, 30), (S800, "t2", "Car", 50.0, 30, 38.0, 30),
                    (S1600, "t1", "Car", 10.0, 10, 20.0, 31), (S1600, "t2", "Car", 50.0, 30, 40.0, 31)]


@pytest.mark.parametrize("form", ["gz", "csv", "json"])
def test_yes_when_the_paper_sign_is_beyond_two_se(tmp_path, form):
    # |D| = 1.75 > 2 SE = 0.75 and the paper's sign (800x450 worse): yes. The same from
    # tracklets.csv.gz, tracklets.csv and the old results.json list.
    experiment(tmp_path, "table5", TABLE5_CELLS, tracklets=TABLE5_TRACKLETS, form=form)
    assert row(ok(tmp_path), "(Table V)") == (
        "| 800x450 masks cost accuracy (Table V) | **yes** | 800x450 33.25 / 30.00 against 1600x900 35.00 / 31.00 "
        "(-1.75 / -1.00) [2 SE 0.75] | table5/report.md |")


def test_the_csv_comes_before_the_json_list(tmp_path):
    # results.json still has a list (scores of 0, which give no SE: they do not give back the
    # table); tracklets.csv.gz is there too and is the one read.
    folder = experiment(tmp_path, "table5", TABLE5_CELLS, tracklets=TABLE5_TRACKLETS)
    doc = results_json(TABLE5_CELLS, tracklets=[t[:5] + (0.0, 0) for t in TABLE5_TRACKLETS])
    (folder / "results.json").write_text(json.dumps(doc))
    assert "| **yes** |" in row(ok(tmp_path), "(Table V)")
    assert "[2 SE 0.75]" in row(ok(tmp_path), "(Table V)")
    (folder / "tracklets.csv.gz").unlink()
    assert "| **yes (no SE)** |" in row(ok(tmp_path), "(Table V)")


def test_no_when_the_opposite_sign_is_beyond_two_se(tmp_path):
    # Oracle masks against mask files, tracklets of 10 and 30 frames: mask files 30 and 50 (pooled
    # (300 + 1500) / 40 = 45), oracle 28 and 49 (pooled (280 + 1470) / 40 = 43.75): D = -1.25,
    # d = (-2, -1), d - D = (-0.75, 0.25), SE = sqrt(2 * (7.5^2 + 7.5^2)) / 40 = 0.375. The paper
    # says > 0; |D| = 1.25 > 0.75: no.
    experiment(tmp_path, "ablation-oracle-masks", [(FILES, "", "Mean", 45, 40), (ORACLE, "", "Mean", 43.75, 41)],
               tracklets=[(FILES, "a", "Car", 5.0, 10, 30.0, 40), (FILES, "b", "Car", 5.0, 30, 50.0, 40),
                          (ORACLE, "a", "Car", 5.0, 10, 28.0, 41), (ORACLE, "b", "Car", 5.0, 30, 49.0, 41)])
    assert row(ok(tmp_path), "oracle masks are an upper bound") == (
        "| (beyond the paper) oracle masks are an upper bound | **no** | oracle masks 43.75 / 41.00 against mask files "
        "45.00 / 40.00 (-1.25 / +1.00) [2 SE 0.75] | ablation-oracle-masks/report.md |")


def strategy(k):
    return f"p2p-lite-cues [cues-s{k}]"


def test_no_measurable_difference_within_two_se(tmp_path):
    # Table II, two tracklets of 10 frames: s1 20 and 30 (25), s2 22 and 26 (24), s3 28 and 24
    # (26). The best other is s1; s3 - s1: d = (8, -6), D = 1, SE = |8 - (-6)| / 2 = 7, 2 SE = 14
    # > 1: no measurable difference.
    scores = {1: (20.0, 30.0), 2: (22.0, 26.0), 3: (28.0, 24.0)}
    experiment(tmp_path, "table2", [(strategy(k), "", "Mean", sum(s) / 2, 50) for k, s in scores.items()],
               tracklets=[(strategy(k), token, "Car", 12.0, 10, s[i], 50)
                          for k, s in scores.items() for i, token in enumerate(("x", "y"))])
    assert row(ok(tmp_path), "(Table II)") == (
        "| Strategy 3 best (Table II) | **no measurable difference** | s1 25.00 / 50.00, s2 24.00 / 50.00, s3 26.00 / 50.00 "
        "(s3 minus the best other: +1.00 Success [2 SE 14.00, within noise]) | table2/report.md |")


@pytest.mark.parametrize("low, expected", [
    # Two tracklets of 10 frames, 1600x900 30 and 40 (35). 800x450 29.5 and 37.5 (33.5): d = (-0.5,
    # -2.5), D = -1.5, SE = |-0.5 - (-2.5)| / 2 = 1: SE < |D| < 2 SE = 2, no measurable difference.
    ((29.5, 37.5), "(-1.50 / +0.00) [2 SE 2.00, within noise]"),
    # 800x450 29 and 37 (33): d = (-1, -3), D = -2, SE = 1: |D| = 2 SE exactly is not beyond it.
    ((29.0, 37.0), "(-2.00 / +0.00) [2 SE 2.00, within noise]"),
    # 800x450 29 and 36.5 (32.75): d = (-1, -3.5), D = -2.25, SE = 1.25: 2 SE = 2.5 > 2.25.
    ((29.0, 36.5), "(-2.25 / +0.00) [2 SE 2.50, within noise]")])
def test_no_measurable_difference_up_to_two_se(tmp_path, low, expected):
    experiment(tmp_path, "table5", [(S800, "", "Mean", sum(low) / 2, 0), (S1600, "", "Mean", 35, 0)],
               tracklets=pairs(S1600, S800, "Car", ("i", "j"), (30.0, 40.0), low))
    assert row(ok(tmp_path), "(Table V)").endswith(f"| **no measurable difference** | 800x450 {sum(low) / 2:.2f} / 0.00 "
                                                   f"against 1600x900 35.00 / 0.00 {expected} | table5/report.md |")


def cues_experiment(root, name, lite_off, lite_on, style_off, style_on, lite_on_scores, style_on_scores):
    """Table I / VI with two tracklets of 10 and 30 frames; off scores (20, 40) for the lite and
    (40, 40) for the style tracker."""
    runs = [(lite_off, (20.0, 40.0)), (lite_on, lite_on_scores), (style_off, (40.0, 40.0)), (style_on, style_on_scores)]
    pooled = lambda s: (10 * s[0] + 30 * s[1]) / 40
    experiment(root, name, [(label, "", "Mean", pooled(s), pooled(s)) for label, s in runs],
               tracklets=[(label, token, "Car", 20.0, frames, s[i], s[i])
                          for label, s in runs for i, (token, frames) in enumerate((("u", 10), ("v", 30)))])


# The style halves below: on 50 and 36 (pooled (500 + 1080) / 40 = 39.5) against 40: D = -0.5,
# d = (10, -4), d - D = (10.5, -3.5), SE = sqrt(2 * (105^2 + 105^2)) / 40 = 5.25, 2 SE = 10.5: no
# measurable difference.
STYLE_ON = (50.0, 36.0)


def test_in_part_when_one_half_is_yes(tmp_path):
    # Table I, lite: on 22 and 41 (pooled 36.25) against 35: D = 1.25, d = (2, 1), d - D =
    # (0.75, -0.25), SE = 0.375, 2 SE = 0.75 < 1.25: yes. Style: no measurable difference. In part.
    cues_experiment(tmp_path, "table1", OFF, ON, "p2p-style [cues-off]", "p2p-style [cues-on]", (22.0, 41.0), STYLE_ON)
    assert row(ok(tmp_path), "(Table I)") == (
        "| Cues raise Success and Precision of the baseline (Table I) | **in part** | p2p-lite 35.00 / 35.00 -> 36.25 / 36.25 "
        "(+1.25 / +1.25) [2 SE 0.75]; p2p-style 40.00 / 40.00 -> 39.50 / 39.50 (-0.50 / -0.50) [2 SE 10.50, within noise] "
        "| table1/report.md |")


def test_halves_no_and_no_measurable_difference_make_no(tmp_path):
    # Table VI, lite: on 18 and 39 (pooled 33.75) against 35: D = -1.25, d = (-2, -1), SE =
    # 0.375, 2 SE = 0.75 < 1.25 and the opposite sign: no. Style: no measurable difference. No.
    cues_experiment(tmp_path, "table6", "m2track-lite [cues-off]", "m2track-lite-cues [cues-on]", "m2track-style [cues-off]",
                    "m2track-style [cues-on]", (18.0, 39.0), STYLE_ON)
    assert row(ok(tmp_path), "(Table VI)") == (
        "| ... and of an M2Track-type tracker (Table VI) | **no** | m2track-lite 35.00 / 35.00 -> 33.75 / 33.75 (-1.25 / -1.25) "
        "[2 SE 0.75]; m2track-style 40.00 / 40.00 -> 39.50 / 39.50 (-0.50 / -0.50) [2 SE 10.50, within noise] | table6/report.md |")


def test_both_halves_yes_make_yes(tmp_path):
    # Style on 44 and 42 (pooled (440 + 1260) / 40 = 42.5) against 40: D = 2.5, d = (4, 2), d - D =
    # (1.5, -0.5), SE = sqrt(2 * (15^2 + 15^2)) / 40 = 0.75, 2 SE = 1.5 < 2.5: yes; lite yes as in
    # test_in_part_when_one_half_is_yes.
    cues_experiment(tmp_path, "table1", OFF, ON, "p2p-style [cues-off]", "p2p-style [cues-on]", (22.0, 41.0), (44.0, 42.0))
    assert "| **yes** | p2p-lite 35.00 / 35.00 -> 36.25 / 36.25 (+1.25 / +1.25) [2 SE 0.75]; p2p-style 40.00 / 40.00 -> " \
           "42.50 / 42.50 (+2.50 / +2.50) [2 SE 1.50] |" in row(ok(tmp_path), "(Table I)")


def pairs(label_off, label_on, category, tokens, off, on, rng=20.0):
    """Tracklets of 10 frames: `tokens` with the scores `off` and `on`."""
    return [(label, token, category, rng, 10, s, s) for label, scores in ((label_off, off), (label_on, on))
            for token, s in zip(tokens, scores)]


def table3_and_car(tmp_path, pedestrian, bicycle, car):
    """Table III (Pedestrian, Bicycle) and Table I (Car) with two tracklets of 10 frames per category:
    each argument is ((off 1, off 2), (on 1, on 2)), the tracklets' Success; a cell is their mean."""
    mean = lambda scores: sum(scores) / len(scores)
    cells, tracklets = [], []
    for category, (off, on), tokens in (("Pedestrian", pedestrian, ("p1", "p2")), ("Bicycle", bicycle, ("b1", "b2"))):
        cells += [(OFF, "", category, mean(off), mean(off)), (ON, "", category, mean(on), mean(on))]
        tracklets += pairs(OFF, ON, category, tokens, off, on)
    experiment(tmp_path, "table3", cells, categories=("Pedestrian", "Bicycle"), tracklets=tracklets)
    off, on = car
    experiment(tmp_path, "table1", [(OFF, "", "Car", mean(off), mean(off)), (ON, "", "Car", mean(on), mean(on))],
               tracklets=pairs(OFF, ON, "Car", ("c1", "c2"), off, on))


def test_table3_compares_gains_with_the_se_of_disjoint_tracklets(tmp_path):
    # Tracklets of 10 frames. Pedestrian: off 30, 40 -> on 32, 44: d = (2, 4), gain 3, SE 1.
    # Bicycle: off 20, 30 -> on 21, 29: d = (1, -1), gain 0, SE 1. Car (Table I): off 50, 60 -> on
    # 48, 60: d = (-2, 0), gain -1, SE 1. Pedestrian minus Car: 4, SE sqrt(1^2 + 1^2) = 1.414, 2 SE
    # = 2.83 < 4: yes. Bicycle minus Car: 1 < 2.83: no measurable difference. In part.
    table3_and_car(tmp_path, ((30.0, 40.0), (32.0, 44.0)), ((20.0, 30.0), (21.0, 29.0)), ((50.0, 60.0), (48.0, 60.0)))
    assert row(ok(tmp_path), "(Table III)") == (
        "| Gains largest for pedestrians and bicycles (Table III) | **in part** | p2p-lite with cues: Pedestrian +3.00 / +3.00 "
        "[2 SE 2.00], Bicycle +0.00 / +0.00 [2 SE 2.00, within noise], against Car -1.00 / -1.00 [2 SE 2.00, within noise]; "
        "Pedestrian minus Car +4.00 Success [2 SE 2.83], Bicycle minus Car +1.00 Success [2 SE 2.83, within noise] "
        "| table3/report.md, table1/report.md |")


@pytest.mark.parametrize("far_first", [True, False])
def test_table4_compares_the_gains_of_the_two_buckets(tmp_path, far_first):
    # Tracklets of 10 frames, near ones at 10 m, far ones at 50 m. Bucket A: off 20, 30 -> on 20,
    # 32: d = (0, 2), gain 1, SE 1. Bucket B: off 10, 20 -> on 13, 25: d = (3, 5), gain 4, SE 1.
    # With B far: far minus near = 3, SE sqrt(1^2 + 1^2) = 1.414, 2 SE = 2.83 < 3: yes. With B
    # near: -3: no.
    a = (20.0, 30.0), (20.0, 32.0)
    b = (10.0, 20.0), (13.0, 25.0)
    far, near = (b, a) if far_first else (a, b)
    pooled = lambda s: sum(s) / 2
    experiment(tmp_path, "table1", [(OFF, "< 30 m", "Mean", pooled(near[0]), 0), (ON, "< 30 m", "Mean", pooled(near[1]), 0),
                                    (OFF, ">= 30 m", "Mean", pooled(far[0]), 0), (ON, ">= 30 m", "Mean", pooled(far[1]), 0)],
               tracklets=pairs(OFF, ON, "Car", ("n1", "n2"), *near, rng=10.0) + pairs(OFF, ON, "Car", ("f1", "f2"), *far, rng=50.0))
    line = row(ok(tmp_path), "(Table IV)")
    if far_first:
        assert line == ("| Gains largest at >= 30 m (Table IV) | **yes** | p2p-lite with cues, Mean: < 30 m +1.00 / +0.00 "
                        "[2 SE 2.00, within noise], >= 30 m +4.00 / +0.00 [2 SE 2.00]; >= 30 m minus < 30 m +3.00 Success "
                        "[2 SE 2.83] "
                        "| table1/report.md (range table) |")
    else:
        assert "| **no** | p2p-lite with cues, Mean: < 30 m +4.00 / +0.00 [2 SE 2.00], >= 30 m +1.00 / +0.00 " \
               "[2 SE 2.00, within noise]; >= 30 m minus < 30 m -3.00 Success [2 SE 2.83] |" in line


def test_table4_needs_the_30_m_edge_and_reads_the_buckets_from_the_report(tmp_path):
    # The buckets and their bounds come from the report (config.range_edges_m and the range
    # table), not from the labels: with the edge at 20 m the claim is not Table IV's.
    cells = [(OFF, "< 20 m", "Mean", 20.0, 0), (ON, "< 20 m", "Mean", 21.0, 0),
             (OFF, ">= 20 m", "Mean", 15.0, 0), (ON, ">= 20 m", "Mean", 19.0, 0)]
    experiment(tmp_path, "table1", cells, range_edges=(20.0,))
    assert ("| Gains largest at >= 30 m (Table IV) | **not run** | table1's range table is not Table IV's (< 30 m, >= 30 m): "
            "its edges are 20 m |") in row(ok(tmp_path), "(Table IV)")


ASSOCIATIONS = {"nearest": (20.0, 30.0), "median": (20.0, 29.0), "front": (19.0, 30.0), "robust": (23.0, 32.0)}


def association_cells(scores):
    return [(f"p2p-lite-cues [cues-{n}]", "", "Mean", sum(s) / 2, 10) for n, s in scores.items()]


def test_association_names_the_best_beyond_two_se(tmp_path):
    # Tracklets of 10 frames: nearest 25, median 24.5, front 24.5, robust 27.5. Robust minus
    # nearest: d = (3, 2), D = 2.5, SE = |3 - 2| / 2 = 0.5, 2 SE = 1 < 2.5: yes (robust).
    experiment(tmp_path, "ablation-association", association_cells(ASSOCIATIONS),
               tracklets=[(f"p2p-lite-cues [cues-{n}]", t, "Car", 5.0, 10, s[i], 10)
                          for n, s in ASSOCIATIONS.items() for i, t in enumerate(("g", "h"))])
    assert row(ok(tmp_path), "depth association") == (
        "| (beyond the paper) a better depth association than nearest helps | **yes (robust)** | nearest 25.00 / 10.00, "
        "median 24.50 / 10.00, front 24.50 / 10.00, robust 27.50 / 10.00 (robust minus nearest: +2.50 Success [2 SE 1.00]) "
        "| ablation-association/report.md |")


def test_without_per_tracklet_scores_the_sign_decides_and_says_no_se(tmp_path):
    experiment(tmp_path, "table5", [(S800, "", "Mean", 36, 30), (S1600, "", "Mean", 35, 31)])  # +1: the opposite sign
    experiment(tmp_path, "ablation-oracle-masks", [(FILES, "", "Mean", 45, 40), (ORACLE, "", "Mean", 46, 41)])
    experiment(tmp_path, "ablation-association", association_cells(ASSOCIATIONS))
    experiment(tmp_path, "table2", [(strategy(k), "", "Mean", 30, 30) for k in (1, 2, 3)])  # D = 0
    out = ok(tmp_path)
    assert "(Table V) | **no (no SE)** | 800x450 36.00 / 30.00 against 1600x900 35.00 / 31.00 (+1.00 / -1.00) |" in out
    assert "upper bound | **yes (no SE)** | oracle masks 46.00 / 41.00 against mask files 45.00 / 40.00 (+1.00 / +1.00) |" in out
    assert "helps | **yes (robust, no SE)** |" in out
    assert "(Table II) | **no measurable difference (no SE)** |" in out


def test_scores_that_do_not_give_back_the_table_give_no_se(tmp_path):
    # The table's D must equal the frame-weighted mean of the tracklets' differences within
    # 1e-5 * max(1, |D|) = 1.75e-5 (the CSV has 10 significant digits): 33.25 + 1e-6 passes,
    # 33.25 + 1e-3 does not.
    for shift, expected in ((1e-6, "| **yes** |"), (1e-3, "| **yes (no SE)** |")):
        experiment(tmp_path, "table5", [(S800, "", "Mean", 33.25 + shift, 30), (S1600, "", "Mean", 35, 31)], tracklets=TABLE5_TRACKLETS)
        assert expected in row(ok(tmp_path), "(Table V)")


def test_a_score_less_tracklet_is_left_out(tmp_path):
    # A third tracklet without scores (empty success and precision) in both runs: the SE is that
    # of the other two, 0.375.
    extra = [(S800, "t3", "Car", 10.0, 5, None, None), (S1600, "t3", "Car", 10.0, 5, None, None)]
    experiment(tmp_path, "table5", TABLE5_CELLS, tracklets=TABLE5_TRACKLETS + extra)
    assert "[2 SE 0.75] |" in row(ok(tmp_path), "(Table V)")


@pytest.mark.parametrize("kinds, expected", [
    (["yes", "yes"], "yes"), (["yes", "none"], "in part"), (["no", "yes"], "in part"), (["no", "none"], "no"),
    (["no", "no"], "no"), (["none", "none"], "no measurable difference")])
def test_halves_combine(kinds, expected):
    sys.dont_write_bytecode = True
    spec = importlib.util.spec_from_file_location("claims", CLAIMS)
    claims = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(claims)
    assert claims.say(claims.combine([(k, True) for k in kinds])) == expected
    assert claims.say(claims.combine([(kinds[0], True), (kinds[1], False)])) == expected + " (no SE)"


def test_verdicts_follow_the_reports(tmp_path):
    # Moved from tests/cli/scripts_test.cpp (Claims.VerdictsFollowTheReports); no per-tracklet
    # scores but Table V's (the results.json list), so the sign decides elsewhere.
    experiment(tmp_path, "table1", [(OFF, "", "Mean", 20, 20), (ON, "", "Mean", 22, 21),  # +2 / +1
                                    ("p2p-style [cues-off]", "", "Mean", 40, 40), ("p2p-style [cues-on]", "", "Mean", 39, 41),
                                    (OFF, "", "Car", 30, 30), (ON, "", "Car", 29, 30),  # Car -1
                                    (OFF, "< 30 m", "Mean", 25, 25), (ON, "< 30 m", "Mean", 26, 25),  # +1 near
                                    (OFF, ">= 30 m", "Mean", 10, 10), (ON, ">= 30 m", "Mean", 13.5, 12)])  # +3.5 far
    experiment(tmp_path, "table3", [(OFF, "", "Pedestrian", 30, 40), (ON, "", "Pedestrian", 31, 42),
                                    (OFF, "", "Bicycle", 20, 20), (ON, "", "Bicycle", 19.5, 20)])
    experiment(tmp_path, "table2", [(strategy(1), "", "Mean", 21, 20), (strategy(2), "", "Mean", 23, 20),
                                    (strategy(3), "", "Mean", 22, 22)])
    experiment(tmp_path, "table5", [(S800, "", "Mean", 33.25, 0), (S1600, "", "Mean", 35, 0)],
               tracklets=[t[:6] + (0,) for t in TABLE5_TRACKLETS], form="json")
    out = ok(tmp_path)
    for line in [
            "(Table I) | **in part (no SE)** | p2p-lite 20.00 / 20.00 -> 22.00 / 21.00 (+2.00 / +1.00); "
            "p2p-style 40.00 / 40.00 -> 39.00 / 41.00 (-1.00 / +1.00) |",
            # Pedestrian +1 is a gain and above Car -1; Bicycle -0.5 is above Car but no gain.
            "(Table III) | **in part (no SE)** | p2p-lite with cues: Pedestrian +1.00 / +2.00, Bicycle -0.50 / +0.00, "
            "against Car -1.00 / +0.00; Pedestrian minus Car +2.00 Success, Bicycle minus Car +0.50 Success |",
            "(Table IV) | **yes (no SE)** | p2p-lite with cues, Mean: < 30 m +1.00 / +0.00, >= 30 m +3.50 / +2.00; "
            ">= 30 m minus < 30 m +2.50 Success |",
            "(Table II) | **no (no SE)** | s1 21.00 / 20.00, s2 23.00 / 20.00, s3 22.00 / 22.00 (s3 minus the best other: -1.00 Success) |",
            "(Table V) | **yes** | 800x450 33.25 / 0.00 against 1600x900 35.00 / 0.00 (-1.75 / +0.00) [2 SE 0.75] |",
            "(Table VI) | **not run** | no table6/results.json |",
            "| Fig. 1: cues move cars out of the < 50 points bin | **not run** | no fig1.json |"]:
        assert line in out, line

    # Bad input: one error line naming the file, exit 2.
    report = tmp_path / "table2" / "results.json"
    report.write_text('{"tables": 3}')
    expect_error(tmp_path, report, "not a sotbench report")
    report.write_text('{"tables": [')
    expect_error(tmp_path, report, "not JSON")
    expect_error(report, report, "not a folder")


def test_fig1(tmp_path):
    (tmp_path / "fig1.json").write_text(json.dumps({"categories": {"Car": {"annotations": 200, "raw": [160], "raw_plus_cues": [110]}},
                                                    "all": {"annotations": 400, "raw": [300], "raw_plus_cues": [200]}}))
    assert "| **yes** | cars with < 50 points 80.0% -> 55.0% (paper 81% -> 55%); all annotations 75.0% -> 50.0% |" in ok(tmp_path)


def test_help_states_the_rule():
    r = run("--help")
    assert r.returncode == 0
    for text in ("|D| > 2 SE", "no measurable difference", "yes (no SE)", "in part", "sqrt(SE_1^2 + SE_2^2)", "tracklets.csv.gz"):
        assert text in r.stdout, text


# --- bad input: one line on stderr, "claims.py: error: PATH: ...", nothing on stdout, exit 2.

def expect_error(root, path, text):
    r = run(root)
    assert r.returncode == 2, r.stdout + r.stderr
    assert r.stdout == ""
    assert r.stderr.count("\n") == 1 and r.stderr.endswith("\n"), r.stderr
    assert r.stderr.startswith(f"claims.py: error: {path}: "), r.stderr
    assert text in r.stderr, r.stderr
    assert "Traceback" not in r.stderr


def test_usage_is_one_error_line(tmp_path):
    r = run()
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "usage" in r.stderr
    expect_error(tmp_path / "nosuch", tmp_path / "nosuch", "not a folder")


GOOD_ROW = "p2p-lite-cues,cues-800x450,t1,Car,scene-1,10,10,19,30"


@pytest.mark.parametrize("name, body, text", [
    ("NoHeader", "# only comments\n", "no header line"),
    ("EmptyFile", "", "no header line"),
    ("HeaderWithoutFrames", HEADER.replace(",frames", "") + "\np2p-lite-cues,cues-800x450,t1,Car,s,10,19,30\n", "no column frames"),
    ("WrongHeader", "a,b,c\n1,2,3\n", "no column tracker, variant, tracklet_token"),
    ("TooFewFields", HEADER + "\np2p-lite-cues,cues-800x450,t1,Car,s,10,10,19\n", "8 fields, the header has 9"),
    ("SuccessNotANumber", HEADER + "\n" + GOOD_ROW.replace(",19,", ",abc,") + "\n", "success 'abc' is not a number"),
    ("PrecisionNotANumber", HEADER + "\n" + GOOD_ROW[:-2] + "3O\n", "precision '3O' is not a number"),
    ("RangeNotANumber", HEADER + "\n" + GOOD_ROW.replace(",10,10,", ",far,10,") + "\n", "initial_range_m 'far' is not a number"),
    ("RangeEmpty", HEADER + "\n" + GOOD_ROW.replace(",10,10,", ",,10,") + "\n", "initial_range_m '' is not a number"),
    ("SuccessNaN", HEADER + "\n" + GOOD_ROW.replace(",19,", ",nan,") + "\n", "success nan is not finite"),
    ("RangeInf", HEADER + "\n" + GOOD_ROW.replace(",10,10,", ",inf,10,") + "\n", "initial_range_m inf is not finite"),
    ("PrecisionMinusInf", HEADER + "\n" + GOOD_ROW[:-2] + "-inf\n", "precision -inf is not finite"),
    ("SuccessAbove100", HEADER + "\n" + GOOD_ROW.replace(",19,", ",100.5,") + "\n", "success 100.5 is outside [0, 100]"),
    ("SuccessNegative", HEADER + "\n" + GOOD_ROW.replace(",19,", ",-0.5,") + "\n", "success -0.5 is outside [0, 100]"),
    ("PrecisionAbove100", HEADER + "\n" + GOOD_ROW[:-2] + "101\n", "precision 101 is outside [0, 100]"),
    ("FramesZero", HEADER + "\n" + GOOD_ROW.replace(",10,10,", ",10,0,") + "\n", "frames \"0\" is not a positive integer"),
    ("FramesNegative", HEADER + "\n" + GOOD_ROW.replace(",10,10,", ",10,-3,") + "\n", "frames \"-3\" is not a positive integer"),
    ("FramesFraction", HEADER + "\n" + GOOD_ROW.replace(",10,10,", ",10,2.5,") + "\n", "frames \"2.5\" is not a positive integer"),
    ("FramesEmpty", HEADER + "\n" + GOOD_ROW.replace(",10,10,", ",10,,") + "\n", "frames \"\" is not a positive integer"),
    ("DuplicateRow", HEADER + "\n" + GOOD_ROW + "\n" + GOOD_ROW + "\n", "line 3: a second row for run p2p-lite-cues [cues-800x450]"),
    ("UnterminatedQuote", HEADER + '\n"p2p-lite-cues,cues-800x450,t1,Car,s,10,10,19,30\n', "not CSV"),
])
def test_a_malformed_tracklets_file_is_one_error_line(tmp_path, name, body, text):
    folder = experiment(tmp_path, "table5", TABLE5_CELLS)
    (folder / "tracklets.csv.gz").write_bytes(gzip.compress(body.encode()))
    expect_error(tmp_path, folder / "tracklets.csv.gz", text)


def test_a_malformed_plain_tracklets_csv_is_one_error_line(tmp_path):
    folder = experiment(tmp_path, "table5", TABLE5_CELLS)
    (folder / "tracklets.csv").write_text(HEADER + "\n" + GOOD_ROW.replace(",19,", ",1e999,") + "\n")
    expect_error(tmp_path, folder / "tracklets.csv", "success 1e999 is not finite")


@pytest.mark.parametrize("name, data, text", [
    ("NotGzip", b"tracker,variant\n", "bad gzip data"),
    ("TruncatedGzip", gzip.compress(((HEADER + "\n" + GOOD_ROW + "\n") * 50).encode())[:60], "bad gzip data"),
    ("NotUtf8", gzip.compress(b"\xff\xfe" + HEADER.encode()), "not UTF-8"),
])
def test_bad_gzip_is_one_error_line(tmp_path, name, data, text):
    folder = experiment(tmp_path, "table5", TABLE5_CELLS)
    (folder / "tracklets.csv.gz").write_bytes(data)
    expect_error(tmp_path, folder / "tracklets.csv.gz", text)


def test_a_tracklets_folder_is_one_error_line(tmp_path):
    folder = experiment(tmp_path, "table5", TABLE5_CELLS)
    (folder / "tracklets.csv.gz").mkdir()
    expect_error(tmp_path, folder / "tracklets.csv.gz", "is a folder")


@pytest.mark.parametrize("field, value, text", [
    ("frames", "x", 'frames "x" is not a positive integer'), ("frames", True, "frames true is not a positive integer"),
    ("success", 120.0, "success 120.0 is outside [0, 100]"), ("initial_range_m", None, "initial_range_m null is not a number"),
    ("tracker", 3, "tracker 3 is not a string")])
def test_a_malformed_json_tracklets_list_is_one_error_line(tmp_path, field, value, text):
    folder = experiment(tmp_path, "table5", TABLE5_CELLS, tracklets=TABLE5_TRACKLETS, form="json")
    doc = json.loads((folder / "results.json").read_text())
    doc["tracklets"][1][field] = value
    (folder / "results.json").write_text(json.dumps(doc))
    expect_error(tmp_path, folder / "results.json", f"tracklets[1]: {text}")


@pytest.mark.parametrize("cell, text", [
    ({"success": 101, "precision": 30}, "success 101 is outside [0, 100]"),
    ({"success": 33, "precision": -1}, "precision -1 is outside [0, 100]"),
    ({"success": float("nan"), "precision": 30}, "success nan is not finite"),
    ({"success": 33, "precision": float("inf")}, "precision inf is not finite"),
    ({"success": "33", "precision": 30}, 'success "33" is not a number'),
    ({"success": 33}, "expected an object with success and precision"),
])
def test_a_bad_table_cell_names_file_row_and_category(tmp_path, cell, text):
    folder = experiment(tmp_path, "table5", TABLE5_CELLS)
    doc = json.loads((folder / "results.json").read_text())
    doc["tables"][0]["rows"][0]["cells"]["Car"] = cell
    (folder / "results.json").write_text(json.dumps(doc))  # NaN and Infinity as JSON allows them in Python
    expect_error(tmp_path, folder / "results.json", f"table 'main', row '{S800}', Car: {text}")


def test_a_bad_range_cell_names_the_bucket(tmp_path):
    folder = experiment(tmp_path, "table1", [(OFF, ">= 30 m", "Mean", 10, 150)])
    expect_error(tmp_path, folder / "results.json", f"table 'range', row '{OFF}' (>= 30 m), Mean: precision 150 is outside [0, 100]")


def special_results_json(kind, path):
    if kind == "folder":
        path.mkdir()
    elif kind == "fifo":
        os.mkfifo(path)
    elif kind == "device":
        path.symlink_to("/dev/zero")
    elif kind == "huge":
        with open(path, "wb") as f:
            f.truncate(512 * 1024 * 1024 + 1)  # sparse
    elif kind == "dangling":
        path.symlink_to(path.parent / "nosuch")


@pytest.mark.parametrize("kind, text", [("folder", "is a folder"), ("fifo", "not a regular file"), ("device", "not a regular file"),
                                        ("huge", "larger than 512 MB"), ("dangling", "No such file or directory")])
def test_a_results_json_that_is_no_regular_file(tmp_path, kind, text):
    (tmp_path / "table5").mkdir()
    special_results_json(kind, tmp_path / "table5" / "results.json")
    expect_error(tmp_path, tmp_path / "table5" / "results.json", text)


@pytest.mark.parametrize("kind", ["folder", "fifo"])
def test_a_fig1_json_that_is_no_regular_file(tmp_path, kind):
    special_results_json(kind, tmp_path / "fig1.json")
    expect_error(tmp_path, tmp_path / "fig1.json", "is a folder" if kind == "folder" else "not a regular file")


@pytest.mark.parametrize("text, message", [
    (b"\xff{}", "not UTF-8"), (b"[" * 100000, "not JSON"), (b"[]", "not a sotbench report"),
    (b'{"tables": [], "categories": 5}', "'categories' is not a list")])
def test_a_results_json_that_is_no_report(tmp_path, text, message):
    (tmp_path / "table5").mkdir()
    (tmp_path / "table5" / "results.json").write_bytes(text)
    expect_error(tmp_path, tmp_path / "table5" / "results.json", message)


def test_table3_needs_a_gain_not_only_a_smaller_loss(tmp_path):
    # Tracklets of 10 frames. Pedestrian: off 30, 40 -> on 31, 39: d = (1, -1), gain 0, SE 1.
    # Bicycle the same. Car (Table I): off 50, 60 -> on 46, 57: d = (-4, -3), gain -3.5, SE 0.5.
    # Each category minus Car: +3.5, SE sqrt(1 + 0.25) = 1.118, 2 SE 2.24 < 3.5, but the category's
    # own gain 0 is within its 2 SE 2: the cues lose less on it, they do not gain. Both halves are
    # "no measurable difference", so is the claim.
    table3_and_car(tmp_path, ((30.0, 40.0), (31.0, 39.0)), ((30.0, 40.0), (31.0, 39.0)), ((50.0, 60.0), (46.0, 57.0)))
    line = row(ok(tmp_path), "(Table III)")
    assert "| **no measurable difference** |" in line, line
    assert "Pedestrian minus Car +3.50 Success [2 SE 2.24]" in line, line

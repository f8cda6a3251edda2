#!/usr/bin/env python3
"""The paper's claims, checked against a reproduction's reports.

    python3 scripts/claims.py results/val

Reads RESULTS/<experiment>/results.json (written by `bash scripts/reproduce.sh`, one folder per
config of configs/experiments/paper/) and RESULTS/fig1.json, and prints one row per claim of the
MVCTrack paper: the verdict, the numbers it rests on (Success / Precision, frame-weighted Mean of
the experiment's categories unless a category is named) and the file they come from. Every number
in results/README.md's claims table is printed by this script.

Beside each Success difference of two runs on the same tracklets: "[2 SE x]", twice its standard
error over tracklets (paired, frame-weighted; see Reports.paired_se), and "within noise" when the
difference is smaller than that: another sample of tracklets could reverse it.

Verdicts (Success decides, Precision is shown beside it; the noise does not change a verdict):
  yes      the claim holds on this data
  no       it does not
  in part  the claim has two halves (e.g. "pedestrians and bicycles") and only one holds, or the
           direction holds but the gain is not positive
A claim whose experiment, or a row it needs, is missing from RESULTS is reported as "not run"
(e.g. after `reproduce.sh --only`, or configs with other trackers).
Exit status: 0, or 2 with one error line when RESULTS or a report in it cannot be read.
"""
import json
import os
import sys


def fail(message):
    print(f"claims.py: error: {message}", file=sys.stderr)
    sys.exit(2)


class Missing(Exception):
    """A row or cell a claim needs is not in the report (an experiment run with other trackers)."""


class Reports:
    def __init__(self, folder):
        self.folder = folder
        self.cache = {}

    def has(self, path):
        """Whether RESULTS/path is a file."""
        return os.path.isfile(os.path.join(self.folder, path))

    def load(self, name):
        if name not in self.cache:
            path = os.path.join(self.folder, name, "results.json")
            try:
                with open(path, encoding="utf-8") as f:
                    self.cache[name] = json.load(f)
            except (OSError, ValueError) as e:
                fail(f"{path}: {e}")
            tables = self.cache[name].get("tables") if isinstance(self.cache[name], dict) else None
            if not isinstance(tables, list) or not all(
                    isinstance(t, dict) and isinstance(t.get("rows", []), list)
                    and all(isinstance(row, dict) and isinstance(row.get("cells", {}), dict) for row in t.get("rows", []))
                    for t in tables):
                fail(f"{path}: not a sotbench report (expected an object whose 'tables' are objects with 'rows' and their 'cells')")
        return self.cache[name]

    def cell(self, name, label, category="Mean", bucket=""):
        """(success, precision) of the row `label` of experiment `name`: in the main table, or with
        a `bucket` ("< 30 m", ">= 30 m") in the range table."""
        table = "range" if bucket else "main"
        results = self.load(name)
        for t in results.get("tables", []):
            if t.get("id") != table:
                continue
            for row in t.get("rows", []):
                if row.get("kind") == "ours" and row.get("label") == label and row.get("bucket", "") == bucket:
                    c = row.get("cells", {}).get(category)
                    if c is None:
                        raise Missing(f"no {category} cell in row '{label}' of {name}/results.json")
                    try:
                        value = float(c["success"]), float(c["precision"])
                        if not all(v == v and abs(v) != float("inf") for v in value):
                            raise ValueError("not finite")
                        return value
                    except (KeyError, TypeError, ValueError, IndexError):
                        fail(f"{self.folder}/{name}/results.json: row '{label}', {category}: no finite success and precision")
        where = f"'{table}' table" + (f" ({bucket})" if bucket else "")
        raise Missing(f"no row '{label}' in the {where} of {name}/results.json")

    def paired_se(self, name, label_a, label_b, category="Mean", bucket=""):
        """Standard error of the Success difference b - a, from the per-tracklet records.

        Pooled Success is the frame-weighted mean of the tracklets' Success (the curve is pooled
        over frames and its area is linear in it), so the difference of two runs on the same
        tracklets is a ratio estimate over tracklets: SE = sqrt(n / (n - 1) * sum (w_i (d_i - D))^2) / sum w_i
        with w_i the frames and d_i the paired difference of tracklet i. None when the report has
        no per-tracklet records for both runs, or when they do not give back the table's difference.
        """
        results = self.load(name)
        records = results.get("tracklets")
        if not isinstance(records, list):
            return None
        categories = [c.get("category") for c in results.get("categories", []) if isinstance(c, dict)]
        wanted = set(categories) if category == "Mean" else {category}

        def run_of(label):
            tracker, _, variant = label.rpartition(" [")
            return tracker, variant.rstrip("]")

        runs = {run_of(label_a): {}, run_of(label_b): {}}
        try:
            for t in records:
                key = (t["tracker"], t["variant"])
                if key not in runs or t["category"] not in wanted:
                    continue
                if bucket == "< 30 m" and not t["initial_range_m"] < 30 or bucket == ">= 30 m" and not t["initial_range_m"] >= 30:
                    continue
                runs[key][t["tracklet_token"]] = (float(t["frames"]), float(t["success"]))
        except (KeyError, TypeError, ValueError):
            return None
        a, b = runs[run_of(label_a)], runs[run_of(label_b)]
        if not a or a.keys() != b.keys():
            return None
        w = {k: a[k][0] for k in a}
        total = sum(w.values())
        diff = {k: b[k][1] - a[k][1] for k in a}
        mean = sum(w[k] * diff[k] for k in a) / total
        cell = self.cell(name, label_b, category, bucket)[0] - self.cell(name, label_a, category, bucket)[0]
        if abs(cell - mean) > 1e-6 * max(1.0, abs(cell)):
            return None
        n = len(a)
        if n < 2:
            return None
        return (n / (n - 1) * sum((w[k] * (diff[k] - mean)) ** 2 for k in a)) ** 0.5 / total


def noise(d, se):
    """' (+-2 SE 0.31)' and, when |d| < 2 SE, ' within noise'."""
    if se is None:
        return ""
    return f" [2 SE {2 * se:.2f}{', within noise' if abs(d) < 2 * se else ''}]"


def sp(pair):
    return f"{pair[0]:.2f} / {pair[1]:.2f}"


def delta(a, b):
    """b - a, both halves."""
    return b[0] - a[0], b[1] - a[1]


def sd(pair):
    return f"{pair[0]:+.2f} / {pair[1]:+.2f}"


def claims(r):
    rows = []

    def add(claim, needs, fn):
        """A row from fn() when every file of `needs` (paths in RESULTS) exists, else "not run"."""
        missing = [n for n in needs if not r.has(n)]
        if missing:
            rows.append((claim, "not run", f"no {', '.join(missing)}", ""))
            return
        try:
            rows.append((claim,) + fn())
        except Missing as e:
            rows.append((claim, "not run", str(e), ""))

    def change(name, label_a, label_b, category="Mean", bucket=""):
        """Both runs' cells, b - a, and the noise note of the Success difference."""
        a, b = r.cell(name, label_a, category, bucket), r.cell(name, label_b, category, bucket)
        d = delta(a, b)
        return a, b, d, noise(d[0], r.paired_se(name, label_a, label_b, category, bucket))

    def cues_raise(table, off, on, style_off, style_on, what):
        a, b, d, n = change(table, off, on)
        c, e, f, m = change(table, style_off, style_on)
        up, style_up = d[0] > 0 and d[1] > 0, f[0] > 0 and f[1] > 0
        verdict = "yes" if up and style_up else ("in part" if up or style_up else "no")
        return (verdict, f"{what}-lite {sp(a)} -> {sp(b)} ({sd(d)}){n}; {what}-style {sp(c)} -> {sp(e)} ({sd(f)}){m}", f"{table}/report.md")

    add("Cues raise Success and Precision of the baseline (Table I)", ["table1/results.json"],
        lambda: cues_raise("table1", "p2p-lite [cues-off]", "p2p-lite-cues [cues-on]", "p2p-style [cues-off]",
                           "p2p-style [cues-on]", "p2p"))
    add("... and of an M2Track-type tracker (Table VI)", ["table6/results.json"],
        lambda: cues_raise("table6", "m2track-lite [cues-off]", "m2track-lite-cues [cues-on]", "m2track-style [cues-off]",
                           "m2track-style [cues-on]", "m2track"))

    off, on = "p2p-lite [cues-off]", "p2p-lite-cues [cues-on]"

    def small_objects():
        *_, ped, ped_n = change("table3", off, on, "Pedestrian")
        *_, bike, bike_n = change("table3", off, on, "Bicycle")
        *_, car, car_n = change("table1", off, on, "Car")
        held = [g[0] > 0 and g[0] > car[0] for g in (ped, bike)]
        verdict = "yes" if all(held) else ("in part" if any(held) else "no")
        return (verdict, f"p2p-lite with cues: Pedestrian {sd(ped)}{ped_n}, Bicycle {sd(bike)}{bike_n}, against Car {sd(car)}{car_n}",
                "table3/report.md, table1/report.md")

    add("Gains largest for pedestrians and bicycles (Table III)", ["table1/results.json", "table3/results.json"], small_objects)

    def far_objects():
        *_, near, near_n = change("table1", off, on, bucket="< 30 m")
        *_, far, far_n = change("table1", off, on, bucket=">= 30 m")
        verdict = "yes" if far[0] > near[0] and far[0] > 0 else ("in part" if far[0] > near[0] else "no")
        return (verdict, f"p2p-lite with cues, Mean: < 30 m {sd(near)}{near_n}, >= 30 m {sd(far)}{far_n}", "table1/report.md (range table)")

    add("Gains largest at >= 30 m (Table IV)", ["table1/results.json"], far_objects)

    def strategies():
        s = {k: r.cell("table2", f"p2p-lite-cues [cues-s{k}]") for k in (1, 2, 3)}
        best = max(s, key=lambda k: (s[k][0], -k))
        other = max((1, 2), key=lambda k: (s[k][0], -k))
        *_, d, n = change("table2", f"p2p-lite-cues [cues-s{other}]", "p2p-lite-cues [cues-s3]")
        verdict = "yes" if best == 3 else "no"
        return (verdict, f"s1 {sp(s[1])}, s2 {sp(s[2])}, s3 {sp(s[3])} (s3 minus the best other: {d[0]:+.2f} Success{n})", "table2/report.md")

    add("Strategy 3 best (Table II)", ["table2/results.json"], strategies)

    def resolution():
        high, low, d, n = change("table5", "p2p-lite-cues [cues-1600x900]", "p2p-lite-cues [cues-800x450]")
        verdict = "yes" if d[0] < 0 else "no"
        return (verdict, f"800x450 {sp(low)} against 1600x900 {sp(high)} ({sd(d)}){n}", "table5/report.md")

    add("800x450 masks cost accuracy (Table V)", ["table5/results.json"], resolution)

    def fig1():
        path = os.path.join(r.folder, "fig1.json")
        try:
            with open(path, encoding="utf-8") as f:
                s = json.load(f)
            car = s["categories"]["Car"]
            every = s["all"]
            share = lambda d, key: 100.0 * d[key][0] / d["annotations"]
            c0, c1, a0, a1 = share(car, "raw"), share(car, "raw_plus_cues"), share(every, "raw"), share(every, "raw_plus_cues")
        except (OSError, ValueError, KeyError, TypeError, IndexError, ZeroDivisionError) as e:
            fail(f"{path}: not a sotbench stats file (Fig. 1: all and categories.Car with annotations, raw, raw_plus_cues): {e!r}")
        verdict = "yes" if c1 < c0 else "no"
        return (verdict, f"cars with < 50 points {c0:.1f}% -> {c1:.1f}% (paper 81% -> 55%); all annotations {a0:.1f}% -> {a1:.1f}%",
                "fig1.md")

    add("Fig. 1: cues move cars out of the < 50 points bin", ["fig1.json"], fig1)

    def association():
        names = ["nearest", "median", "front", "robust"]
        s = {n: r.cell("ablation-association", f"p2p-lite-cues [cues-{n}]") for n in names}
        best = max(names, key=lambda n: (s[n][0], -names.index(n)))
        verdict, gain = "no", ""
        if best != "nearest":
            *_, d, n = change("ablation-association", "p2p-lite-cues [cues-nearest]", f"p2p-lite-cues [cues-{best}]")
            verdict, gain = f"yes ({best})", f" ({best} minus nearest: {d[0]:+.2f} Success{n})"
        return (verdict, ", ".join(f"{n} {sp(s[n])}" for n in names) + gain, "ablation-association/report.md")

    add("(beyond the paper) a better depth association than nearest helps", ["ablation-association/results.json"], association)

    def oracle():
        files, masks, d, n = change("ablation-oracle-masks", "p2p-lite-cues [cues-mask-files]", "p2p-lite-cues [cues-oracle-masks]")
        verdict = "yes" if d[0] > 0 else "no"
        return (verdict, f"oracle masks {sp(masks)} against mask files {sp(files)} ({sd(d)}){n}", "ablation-oracle-masks/report.md")

    add("(beyond the paper) oracle masks are an upper bound", ["ablation-oracle-masks/results.json"], oracle)
    return rows


def main(argv):
    if len(argv) == 2 and argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0
    if len(argv) != 2:
        fail("usage: python3 scripts/claims.py RESULTS (e.g. results/val)")
    folder = argv[1]
    if not os.path.isdir(folder):
        fail(f"{folder[:200]}: not a folder")
    rows = claims(Reports(folder))
    print("| claim (paper) | this data | by how much: Success / Precision | file |")
    print("|---|---|---|---|")
    for claim, verdict, numbers, source in rows:
        print(f"| {claim} | **{verdict}** | {numbers} | {source} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

#!/usr/bin/env python3
"""The paper's claims, checked against a reproduction's reports.

    python3 scripts/claims.py results/val

Reads RESULTS/<experiment>/results.json (written by `bash scripts/reproduce.sh`, one folder per
config of configs/experiments/paper/), the per-tracklet scores beside it (tracklets.csv.gz, else
tracklets.csv, else the "tracklets" list of an older results.json) and RESULTS/fig1.json, and
prints one row per claim of the MVCTrack paper: the verdict, the numbers it rests on (Success /
Precision, frame-weighted Mean of the experiment's categories unless a category is named) and the
file they come from. Every number in results/README.md's claims table is printed by this script.

Noise. Beside each Success difference D of two runs on the same tracklets: "[2 SE x]", twice its
standard error over tracklets (paired, frame-weighted; see Reports.paired_se), and "within noise"
when |D| <= 2 SE: another sample of tracklets could reverse it. A difference of two gains measured
on disjoint tracklets (Table III: a category's gain minus the Car gain; Table IV: the gain at
>= 30 m minus the gain at < 30 m) has SE = sqrt(SE_1^2 + SE_2^2) of the two gains' paired SEs.

Verdicts. Success decides (Precision is shown beside it). Each claim is a Success difference D
with the sign the paper gives it:
  Table I, VI    cues-on minus cues-off > 0, for the -lite and for the -style tracker (two halves)
  Table III      for Pedestrian and for Bicycle (two halves): the gain > 0 and the gain minus the
                 Car gain > 0, both at once (gain = p2p-lite-cues [cues-on] minus p2p-lite
                 [cues-off], Car from Table I)
  Table IV       the gain at >= 30 m > 0 and that gain minus the gain at < 30 m > 0, both at
                 once (Mean)
  Table II       s3 minus the best (highest Success) of s1 and s2 > 0
  Table V        800x450 minus 1600x900 < 0
  association    the best of median, front and robust minus nearest > 0; "yes (NAME)" names it
  oracle masks   oracle masks minus mask files > 0
and its verdict is
  yes                       D has the paper's sign and |D| > 2 SE
  no                        D has the opposite sign and |D| > 2 SE
  no measurable difference  |D| <= 2 SE
  yes (no SE), no (no SE)   no SE could be computed (no per-tracklet scores of both runs, fewer
                            than 2 tracklets, or the scores do not give back the table's
                            difference): by the sign of D alone, marked so that the missing SE
                            shows; "no measurable difference (no SE)" when D = 0.
A claim that needs two differences at once (Table III's halves, Table IV) is yes when both are
yes, no when one is no, else no measurable difference. A claim with two halves combines them:
yes when both are yes, in part when exactly one is, no when one is no and none is yes, else no
measurable difference; "(no SE)" is added when a half has no SE. Where the best of several runs is compared (Table II, association), it is picked on the same
data, which favours the claim slightly. Fig. 1 counts points, it compares no runs: yes when the
share of cars with < 50 points falls with the cues, else no.
A claim whose experiment, or a row or score it needs, is missing from RESULTS is reported as
"not run" (e.g. after `reproduce.sh --only`, or configs with other trackers).

Exit status: 0, or 2 with one error line "claims.py: error: PATH: problem" when RESULTS or a
report in it cannot be read: not a regular file (a folder, FIFO or device), larger than 512 MB,
not JSON or not a sotbench report, a table cell whose success or precision is not finite or
outside [0, 100], or a malformed tracklets file (bad gzip, header without the columns
tracker,variant,tracklet_token,category,scene,initial_range_m,frames,success,precision, a
number that does not parse or is not finite, success or precision outside [0, 100], frames not a
positive integer, two rows for one run and tracklet).
"""
import csv
import gzip
import io
import json
import math
import os
import stat
import sys
import zlib

MAX_BYTES = 512 * 1024 * 1024
COLUMNS = ("tracker", "variant", "tracklet_token", "category", "scene", "initial_range_m", "frames", "success", "precision")


def fail(message):
    print("claims.py: error: " + str(message).replace("\r", " ").replace("\n", " "), file=sys.stderr)
    sys.exit(2)


class Missing(Exception):
    """A row or cell a claim needs is not in the report (an experiment run with other trackers)."""


def read_bounded(path):
    """The bytes of the regular file `path` (at most MAX_BYTES), or one error line and exit 2."""
    try:
        st = os.stat(path)
    except OSError as e:
        fail(f"{path}: {e.strerror or e}")
    if stat.S_ISDIR(st.st_mode):
        fail(f"{path}: is a folder, not a file")
    if not stat.S_ISREG(st.st_mode):
        fail(f"{path}: not a regular file (a FIFO, device or socket)")
    if st.st_size > MAX_BYTES:
        fail(f"{path}: larger than 512 MB ({st.st_size} bytes)")
    try:
        # O_NONBLOCK: should the path have become a FIFO since the stat, opening it does not block.
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
        with os.fdopen(fd, "rb") as f:
            if not stat.S_ISREG(os.fstat(f.fileno()).st_mode):
                fail(f"{path}: not a regular file (a FIFO, device or socket)")
            data = f.read(MAX_BYTES + 1)
    except OSError as e:
        fail(f"{path}: {e.strerror or e}")
    if len(data) > MAX_BYTES:
        fail(f"{path}: larger than 512 MB")
    return data


def read_json(path):
    data = read_bounded(path)
    try:
        return json.loads(data.decode("utf-8"))
    except UnicodeDecodeError as e:
        fail(f"{path}: not UTF-8 text (byte {e.start})")
    except ValueError as e:
        fail(f"{path}: not JSON: {e}")
    except RecursionError:
        fail(f"{path}: not JSON: nested too deeply")


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def score_problem(v):
    """Why `v` is not a Success or Precision (a finite number in [0, 100]), or None."""
    if not is_number(v):
        return f"{json.dumps(v)[:40]} is not a number"
    if not math.isfinite(v):
        return f"{v} is not finite"
    if not 0 <= v <= 100:
        return f"{v} is outside [0, 100]"
    return None


class Reports:
    def __init__(self, folder):
        self.folder = folder
        self.cache = {}
        self.tracklet_cache = {}

    def has(self, path):
        """Whether RESULTS/path exists (it is read, and must be a regular file, when it does)."""
        return os.path.lexists(os.path.join(self.folder, path))

    def load(self, name):
        if name not in self.cache:
            path = os.path.join(self.folder, name, "results.json")
            results = read_json(path)
            tables = results.get("tables") if isinstance(results, dict) else None
            if not isinstance(tables, list) or not all(
                    isinstance(t, dict) and isinstance(t.get("rows", []), list)
                    and all(isinstance(row, dict) and isinstance(row.get("cells", {}), dict) for row in t.get("rows", []))
                    for t in tables):
                fail(f"{path}: not a sotbench report (expected an object whose 'tables' are objects with 'rows' and their 'cells')")
            if not isinstance(results.get("categories", []), list):
                fail(f"{path}: not a sotbench report ('categories' is not a list)")
            for t in tables:
                for row in t.get("rows", []):
                    if row.get("kind") not in ("ours", "floor"):
                        continue  # paper rows, and differences (ours - paper) that may be negative
                    for category, c in row.get("cells", {}).items():
                        where = f"{path}: table '{t.get('id')}', row '{row.get('label')}'"
                        where += f" ({row['bucket']})" if row.get("bucket") else ""
                        if not isinstance(c, dict) or "success" not in c or "precision" not in c:
                            fail(f"{where}, {category}: expected an object with success and precision")
                        for key in ("success", "precision"):
                            problem = None if c[key] is None else score_problem(c[key])
                            if problem:
                                fail(f"{where}, {category}: {key} {problem}")
            self.cache[name] = results
        return self.cache[name]

    def cell(self, name, label, category="Mean", bucket=""):
        """(success, precision) of the row `label` of experiment `name`: in the main table, or with
        a `bucket` (one of range_buckets(name)) in the range table. load() checked the numbers."""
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
                    if c["success"] is None or c["precision"] is None:
                        raise Missing(f"no score in the {category} cell of row '{label}' of {name}/results.json")
                    return float(c["success"]), float(c["precision"])
        where = f"'{table}' table" + (f" ({bucket})" if bucket else "")
        raise Missing(f"no row '{label}' in the {where} of {name}/results.json")

    def run_key(self, name, label):
        """(tracker, variant) of the run whose rows are labelled `label`, as results.json names them."""
        for t in self.load(name).get("tables", []):
            for row in t.get("rows", []):
                if row.get("kind") == "ours" and row.get("label") == label and "tracker" in row:
                    return row["tracker"], row.get("variant", "")
        raise Missing(f"no row '{label}' naming its tracker in {name}/results.json")

    def range_buckets(self, name):
        """The range table's buckets in order, each (label, low, high) [m] of the tracklets' initial
        range, from the report's own edges (config.range_edges_m): low <= range < high."""
        results = self.load(name)
        edges = results.get("config", {}).get("range_edges_m")
        labels = []
        for t in results.get("tables", []):
            if t.get("id") == "range":
                for row in t.get("rows", []):
                    if row.get("bucket") and row["bucket"] not in labels:
                        labels.append(row["bucket"])
        if not isinstance(edges, list) or len(labels) != len(edges) + 1:
            raise Missing(f"no range table with its edges (config.range_edges_m) in {name}/results.json")
        bounds = [float("-inf")] + [float(e) for e in edges] + [float("inf")]
        return [(labels[i], bounds[i], bounds[i + 1]) for i in range(len(labels))]

    def tracklets(self, name):
        """The per-tracklet scores of experiment `name`: a list of (tracker, variant, token,
        category, initial range, frames, success or None), from tracklets.csv.gz, else
        tracklets.csv, else results.json's "tracklets" (older reports); None when there are none."""
        if name not in self.tracklet_cache:
            folder = os.path.join(self.folder, name)
            for file in ("tracklets.csv.gz", "tracklets.csv"):
                path = os.path.join(folder, file)
                if os.path.lexists(path):
                    self.tracklet_cache[name] = read_tracklets_csv(path)
                    break
            else:
                self.tracklet_cache[name] = tracklets_of_json(os.path.join(folder, "results.json"), self.load(name))
        return self.tracklet_cache[name]

    def paired_se(self, name, label_a, label_b, category="Mean", bucket=""):
        """Standard error of the Success difference b - a, from the per-tracklet scores.

        Pooled Success is the frame-weighted mean of the tracklets' Success (the curve is pooled
        over frames and its area is linear in it), so the difference of two runs on the same
        tracklets is a ratio estimate over tracklets: SE = sqrt(n / (n - 1) * sum (w_i (d_i - D))^2) / sum w_i
        with w_i the frames and d_i the paired difference of tracklet i. None when there are no
        per-tracklet scores for both runs on the same tracklets, fewer than 2 of them, or when they
        do not give back the table's difference (within 1e-5 * max(1, |difference|): the CSV
        prints 10 significant digits).
        """
        records = self.tracklets(name)
        if records is None:
            return None
        results = self.load(name)
        categories = [c.get("category") for c in results.get("categories", []) if isinstance(c, dict)]
        wanted = set(categories) if category == "Mean" else {category}

        key_a, key_b = self.run_key(name, label_a), self.run_key(name, label_b)
        low, high = float("-inf"), float("inf")
        if bucket:
            bounds = {b: (lo, hi) for b, lo, hi in self.range_buckets(name)}
            if bucket not in bounds:
                raise Missing(f"no bucket '{bucket}' in the range table of {name}/results.json")
            low, high = bounds[bucket]
        runs = {key_a: {}, key_b: {}}
        for tracker, variant, token, cat, initial_range, frames, success in records:
            key = (tracker, variant)
            if key not in runs or cat not in wanted or not low <= initial_range < high:
                continue
            runs[key][token] = (frames, success)
        a, b = runs[key_a], runs[key_b]
        if not a or a.keys() != b.keys():
            return None
        if any(a[k][0] != b[k][0] for k in a):
            return None  # not the same tracklets
        keys = [k for k in a if a[k][1] is not None and b[k][1] is not None]
        if len(keys) < 2:
            return None
        w = {k: a[k][0] for k in keys}
        total = sum(w.values())
        diff = {k: b[k][1] - a[k][1] for k in keys}
        mean = sum(w[k] * diff[k] for k in keys) / total
        cell = self.cell(name, label_b, category, bucket)[0] - self.cell(name, label_a, category, bucket)[0]
        if abs(cell - mean) > 1e-5 * max(1.0, abs(cell)):
            return None
        n = len(keys)
        return (n / (n - 1) * sum((w[k] * (diff[k] - mean)) ** 2 for k in keys)) ** 0.5 / total


def read_tracklets_csv(path):
    """The records of a tracklets.csv(.gz) (see Reports.tracklets), or one error line and exit 2."""
    data = read_bounded(path)
    if path.endswith(".gz"):
        try:
            with gzip.GzipFile(fileobj=io.BytesIO(data)) as f:
                data = f.read(MAX_BYTES + 1)
        except (OSError, EOFError, zlib.error) as e:
            fail(f"{path}: bad gzip data ({e})")
        if len(data) > MAX_BYTES:
            fail(f"{path}: larger than 512 MB uncompressed")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        fail(f"{path}: not UTF-8 text (byte {e.start} uncompressed)")
    line = 0

    def lines():
        """The lines of the text without the comments (# ...); `line` is the last one's number."""
        nonlocal line
        for line, s in enumerate(io.StringIO(text, newline=""), 1):
            if not s.startswith("#"):
                yield s

    records, seen = [], set()
    header = None
    try:
        for row in csv.reader(lines(), strict=True):
            if not row or row == [""]:
                continue
            if header is None:
                header = {column: i for i, column in reversed(list(enumerate(row)))}
                width = len(row)
                missing = [c for c in COLUMNS if c not in header]
                if missing:
                    fail(f"{path}: line {line}: the header has no column {', '.join(missing)} "
                         f"(expected {','.join(COLUMNS)})")
                continue
            if len(row) != width:
                fail(f"{path}: line {line}: {len(row)} fields, the header has {width}")
            v = {c: row[header[c]] for c in COLUMNS}
            records.append(tracklet_record(v, f"{path}: line {line}", seen))
    except csv.Error as e:
        fail(f"{path}: line {line}: not CSV: {e}")
    if header is None:
        fail(f"{path}: no header line (expected {','.join(COLUMNS)})")
    return records


def tracklet_record(v, where, seen):
    """One record from the text fields `v` (column -> text, or JSON values); `seen` holds the
    (tracker, variant, token) keys so far."""
    for c in ("tracker", "variant", "tracklet_token", "category"):
        if not isinstance(v[c], str):
            fail(f"{where}: {c} {json.dumps(v[c])[:40]} is not a string")

    def number(column, optional=False):
        x = v[column]
        if optional and (x is None or x == ""):
            return None
        if isinstance(x, str):
            try:
                if "_" in x:
                    raise ValueError(x)
                x = float(x)
            except ValueError:
                fail(f"{where}: {column} '{v[column][:40]}' is not a number")
        elif not is_number(x):
            fail(f"{where}: {column} {json.dumps(x)[:40]} is not a number")
        if not math.isfinite(x):
            fail(f"{where}: {column} {v[column]} is not finite")
        return float(x)

    initial_range = number("initial_range_m")
    frames = v["frames"]
    if isinstance(frames, str) and frames.isascii() and frames.isdigit():
        frames = int(frames)
    if not isinstance(frames, int) or isinstance(frames, bool) or frames <= 0:
        fail(f"{where}: frames {json.dumps(v['frames'])[:40]} is not a positive integer")
    success, precision = number("success", True), number("precision", True)
    for column, x in (("success", success), ("precision", precision)):
        if x is not None and not 0 <= x <= 100:
            fail(f"{where}: {column} {v[column]} is outside [0, 100]")
    key = (v["tracker"], v["variant"], v["tracklet_token"])
    if key in seen:
        fail(f"{where}: a second row for run {key[0]} [{key[1]}] and tracklet {key[2][:40]}")
    seen.add(key)
    return v["tracker"], v["variant"], v["tracklet_token"], v["category"], initial_range, frames, success


def tracklets_of_json(path, results):
    """The records of results.json's "tracklets" list (reports written before tracklets.csv.gz),
    or None when it has none."""
    records = results.get("tracklets")
    if not isinstance(records, list):
        return None
    out, seen = [], set()
    for i, t in enumerate(records):
        where = f"{path}: tracklets[{i}]"
        if not isinstance(t, dict) or any(c not in t for c in COLUMNS if c != "scene"):
            fail(f"{where}: expected an object with {', '.join(c for c in COLUMNS if c != 'scene')}")
        out.append(tracklet_record(t, where, seen))
    return out


def noise(d, se):
    """' [2 SE 0.31]', with ', within noise' when |d| <= 2 SE; '' without an SE."""
    if se is None:
        return ""
    return f" [2 SE {2 * se:.2f}{'' if abs(d) > 2 * se else ', within noise'}]"


def outcome(d, se, sign):
    """(kind, measured) of a Success difference d whose paper sign is `sign` (+1 or -1): kind is
    "yes", "no" or "none" (no measurable difference); measured is False without an SE."""
    if se is None:
        return ("yes" if d * sign > 0 else "no" if d * sign < 0 else "none"), False
    if abs(d) <= 2 * se:
        return "none", True
    return ("yes" if d * sign > 0 else "no"), True


def combine(halves):
    """The outcome of a claim with several halves: yes when all are yes, in part when some are,
    no when one is no and none is yes, else none."""
    kinds = [k for k, _ in halves]
    yes = kinds.count("yes")
    kind = "yes" if yes == len(kinds) else "in part" if yes else "no" if "no" in kinds else "none"
    return kind, all(m for _, m in halves)


def both(parts):
    """The outcome of a claim that needs every part at once (a gain, and that gain larger than
    another): yes when all are yes, no when one is no, else none."""
    kinds = [k for k, _ in parts]
    kind = "yes" if all(k == "yes" for k in kinds) else "no" if "no" in kinds else "none"
    return kind, all(m for _, m in parts)


def say(result, name=""):
    """The verdict text of an outcome: 'yes', 'in part (no SE)', 'yes (robust)', ..."""
    kind, measured = result
    text = {"yes": "yes", "no": "no", "in part": "in part", "none": "no measurable difference"}[kind]
    extras = ([name] if name and kind == "yes" else []) + ([] if measured else ["no SE"])
    return text + (f" ({', '.join(extras)})" if extras else "")


def sum_se(*ses):
    """The SE of a sum or difference of independent estimates, None when one has none."""
    return None if any(s is None for s in ses) else math.sqrt(sum(s * s for s in ses))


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
        """Both runs' cells, b - a, and the paired SE of the Success difference (or None)."""
        a, b = r.cell(name, label_a, category, bucket), r.cell(name, label_b, category, bucket)
        return a, b, delta(a, b), r.paired_se(name, label_a, label_b, category, bucket)

    def cues_raise(table, off, on, style_off, style_on, what):
        a, b, d, se = change(table, off, on)
        c, e, f, se_style = change(table, style_off, style_on)
        verdict = combine([outcome(d[0], se, +1), outcome(f[0], se_style, +1)])
        return (say(verdict), f"{what}-lite {sp(a)} -> {sp(b)} ({sd(d)}){noise(d[0], se)}; "
                f"{what}-style {sp(c)} -> {sp(e)} ({sd(f)}){noise(f[0], se_style)}", f"{table}/report.md")

    add("Cues raise Success and Precision of the baseline (Table I)", ["table1/results.json"],
        lambda: cues_raise("table1", "p2p-lite [cues-off]", "p2p-lite-cues [cues-on]", "p2p-style [cues-off]",
                           "p2p-style [cues-on]", "p2p"))
    add("... and of an M2Track-type tracker (Table VI)", ["table6/results.json"],
        lambda: cues_raise("table6", "m2track-lite [cues-off]", "m2track-lite-cues [cues-on]", "m2track-style [cues-off]",
                           "m2track-style [cues-on]", "m2track"))

    off, on = "p2p-lite [cues-off]", "p2p-lite-cues [cues-on]"

    def small_objects():
        *_, ped, ped_se = change("table3", off, on, "Pedestrian")
        *_, bike, bike_se = change("table3", off, on, "Bicycle")
        *_, car, car_se = change("table1", off, on, "Car")
        # Pedestrian (bicycle) and car tracklets are disjoint: the SEs of the gains add in squares.
        halves, against = [], []
        for what, gain, se in (("Pedestrian", ped, ped_se), ("Bicycle", bike, bike_se)):
            d, d_se = gain[0] - car[0], sum_se(se, car_se)
            # A half holds when cues raise this category's Success and raise it more than Car's.
            halves.append(both([outcome(gain[0], se, +1), outcome(d, d_se, +1)]))
            against.append(f"{what} minus Car {d:+.2f} Success{noise(d, d_se)}")
        return (say(combine(halves)),
                f"p2p-lite with cues: Pedestrian {sd(ped)}{noise(ped[0], ped_se)}, Bicycle {sd(bike)}{noise(bike[0], bike_se)}, "
                f"against Car {sd(car)}{noise(car[0], car_se)}; {', '.join(against)}",
                "table3/report.md, table1/report.md")

    add("Gains largest for pedestrians and bicycles (Table III)", ["table1/results.json", "table3/results.json"], small_objects)

    def far_objects():
        # Table IV's buckets: below and from 30 m, the edge the report must have used.
        buckets = r.range_buckets("table1")
        if [(lo, hi) for _, lo, hi in buckets] != [(float("-inf"), 30.0), (30.0, float("inf"))]:
            raise Missing("table1's range table is not Table IV's (< 30 m, >= 30 m): its edges are "
                          + ", ".join(f"{hi:g}" for _, _, hi in buckets[:-1]) + " m")
        (near_label, *_), (far_label, *_) = buckets
        *_, near, near_se = change("table1", off, on, bucket=near_label)
        *_, far, far_se = change("table1", off, on, bucket=far_label)
        # The two buckets are different tracklets: the SEs of the gains add in squares.
        d, d_se = far[0] - near[0], sum_se(far_se, near_se)
        # It holds when cues raise Success at >= 30 m and raise it more there than below 30 m.
        return (say(both([outcome(far[0], far_se, +1), outcome(d, d_se, +1)])),
                f"p2p-lite with cues, Mean: {near_label} {sd(near)}{noise(near[0], near_se)}, {far_label} {sd(far)}{noise(far[0], far_se)}; "
                f"{far_label} minus {near_label} {d:+.2f} Success{noise(d, d_se)}", "table1/report.md (range table)")

    add("Gains largest at >= 30 m (Table IV)", ["table1/results.json"], far_objects)

    def strategies():
        s = {k: r.cell("table2", f"p2p-lite-cues [cues-s{k}]") for k in (1, 2, 3)}
        other = max((1, 2), key=lambda k: (s[k][0], -k))
        *_, d, se = change("table2", f"p2p-lite-cues [cues-s{other}]", "p2p-lite-cues [cues-s3]")
        return (say(outcome(d[0], se, +1)),
                f"s1 {sp(s[1])}, s2 {sp(s[2])}, s3 {sp(s[3])} (s3 minus the best other: {d[0]:+.2f} Success{noise(d[0], se)})",
                "table2/report.md")

    add("Strategy 3 best (Table II)", ["table2/results.json"], strategies)

    def resolution():
        high, low, d, se = change("table5", "p2p-lite-cues [cues-1600x900]", "p2p-lite-cues [cues-800x450]")
        return (say(outcome(d[0], se, -1)), f"800x450 {sp(low)} against 1600x900 {sp(high)} ({sd(d)}){noise(d[0], se)}",
                "table5/report.md")

    add("800x450 masks cost accuracy (Table V)", ["table5/results.json"], resolution)

    def fig1():
        path = os.path.join(r.folder, "fig1.json")
        s = read_json(path)
        try:
            car = s["categories"]["Car"]
            every = s["all"]
            share = lambda d, key: 100.0 * d[key][0] / d["annotations"]
            c0, c1, a0, a1 = share(car, "raw"), share(car, "raw_plus_cues"), share(every, "raw"), share(every, "raw_plus_cues")
            if not all(math.isfinite(x) for x in (c0, c1, a0, a1)):
                raise ValueError("a share is not finite")
        except (ValueError, KeyError, TypeError, IndexError, ZeroDivisionError, OverflowError) as e:
            fail(f"{path}: not a sotbench stats file (Fig. 1: all and categories.Car with annotations, raw, raw_plus_cues): {e!r}")
        verdict = "yes" if c1 < c0 else "no"
        return (verdict, f"cars with < 50 points {c0:.1f}% -> {c1:.1f}% (paper 81% -> 55%); all annotations {a0:.1f}% -> {a1:.1f}%",
                "fig1.md")

    add("Fig. 1: cues move cars out of the < 50 points bin", ["fig1.json"], fig1)

    def association():
        names = ["nearest", "median", "front", "robust"]
        s = {n: r.cell("ablation-association", f"p2p-lite-cues [cues-{n}]") for n in names}
        best = max(names[1:], key=lambda n: (s[n][0], -names.index(n)))
        *_, d, se = change("ablation-association", "p2p-lite-cues [cues-nearest]", f"p2p-lite-cues [cues-{best}]")
        return (say(outcome(d[0], se, +1), best),
                ", ".join(f"{n} {sp(s[n])}" for n in names) + f" ({best} minus nearest: {d[0]:+.2f} Success{noise(d[0], se)})",
                "ablation-association/report.md")

    add("(beyond the paper) a better depth association than nearest helps", ["ablation-association/results.json"], association)

    def oracle():
        files, masks, d, se = change("ablation-oracle-masks", "p2p-lite-cues [cues-mask-files]", "p2p-lite-cues [cues-oracle-masks]")
        return (say(outcome(d[0], se, +1)), f"oracle masks {sp(masks)} against mask files {sp(files)} ({sd(d)}){noise(d[0], se)}",
                "ablation-oracle-masks/report.md")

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
    try:
        rows = claims(Reports(folder))
    except Exception as e:  # a report no check above foresaw: still one line
        fail(f"{folder[:200]}: a report cannot be read ({type(e).__name__}: {str(e)[:200]})")
    print("| claim (paper) | this data | by how much: Success / Precision | file |")
    print("|---|---|---|---|")
    for claim, verdict, numbers, source in rows:
        print(f"| {claim} | **{verdict}** | {numbers} | {source} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

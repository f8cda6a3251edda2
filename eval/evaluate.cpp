#include "eval/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <charconv>
#include <cstdio>
#include <map>
#include <set>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "eval/floors.hpp"
#include "src/core/error.hpp"

namespace sot::eval {

OpeCounts ResultRow::mean() const {
  OpeCounts sum;
  for (const auto& c : cells) sum += c;
  return sum;
}

bool ResultRow::mean_covered() const {
  return std::all_of(covered.begin(), covered.end(), [](bool b) { return b; });
}

namespace {

// One run after matching: the record of every GT frame (nullptr = none).
struct MatchedRun {
  RunSummary summary;
  std::vector<const TrackRecord*> slot;
  std::vector<const TrackRecordSet*> slot_set;
};

// Numbers sort as numbers, other values as text.
bool value_less(const std::string& a, const std::string& b) {
  double x, y;
  const auto ra = std::from_chars(a.data(), a.data() + a.size(), x);
  const auto rb = std::from_chars(b.data(), b.data() + b.size(), y);
  const bool na = ra.ec == std::errc() && ra.ptr == a.data() + a.size();
  const bool nb = rb.ec == std::errc() && rb.ptr == b.data() + b.size();
  if (na && nb && x != y) return x < y;
  if (na != nb) return na;
  return a < b;
}

std::vector<MatchedRun> match(const GroundTruthIndex& gt, const std::vector<const TrackRecordSet*>& predictions,
                              const EvalConfig& config) {
  const std::size_t nf = gt.num_frames();
  const std::size_t nc = gt.gt().categories.size();
  std::vector<MatchedRun> runs;
  std::map<RunKey, int> run_of_key;
  for (const TrackRecordSet* set_ptr : predictions) {
    const TrackRecordSet& set = *set_ptr;
    std::vector<int> global(set.runs.size());
    for (std::size_t r = 0; r < set.runs.size(); ++r) {
      const auto [it, inserted] = run_of_key.try_emplace(set.runs[r], static_cast<int>(runs.size()));
      if (inserted) {
        MatchedRun m;
        m.summary.key = set.runs[r];
        m.summary.covered.assign(nc, false);
        m.slot.assign(nf, nullptr);
        m.slot_set.assign(nf, nullptr);
        runs.push_back(std::move(m));
      }
      global[r] = it->second;
      auto& files = runs[it->second].summary.files;
      if (std::find(files.begin(), files.end(), set.file) == files.end()) files.push_back(set.file);
    }
    for (const TrackRecord& rec : set.records) {
      const std::string where = "line " + std::to_string(rec.line);
      const long f = gt.find_frame(rec.tracklet, rec.sample);
      if (f < 0) {
        if (gt.find_tracklet(rec.tracklet) < 0)
          throw InputError(set.file, where, "unknown tracklet token " + rec.tracklet.str() +
                                                " (not a tracklet of the evaluated split and categories)");
        throw InputError(set.file, where, "sample " + rec.sample.str() + " is not a frame of tracklet " + rec.tracklet.str());
      }
      check_box(rec.box, set.file, where + " (" + gt.describe_frame(static_cast<std::size_t>(f)) + ")", "predicted");
      MatchedRun& run = runs[global[rec.run]];
      if (run.slot[f] != nullptr) {
        const std::string other = run.slot_set[f] == &set ? "line " + std::to_string(run.slot[f]->line)
                                                          : run.slot_set[f]->file + " line " + std::to_string(run.slot[f]->line);
        throw InputError(set.file, where, "duplicate frame for " + run.summary.key.label() + ": " +
                                              gt.describe_frame(static_cast<std::size_t>(f)) + " is also on " + other);
      }
      run.slot[f] = &rec;
      run.slot_set[f] = &set;
      run.summary.covered[gt.category_of(static_cast<std::size_t>(f))] = true;
      ++run.summary.records;
      run.summary.first_frame_records += gt.frame_in_tracklet(static_cast<std::size_t>(f)) == 0;
      run.summary.cue_point_frames += rec.num_points_with_cues >= 0;
    }
  }
  // A category without ground-truth frames has nothing to predict: it counts as covered (its cells
  // stay "-" because they are empty) so it does not blank the Mean.
  std::vector<bool> has_frames(nc, false);
  for (std::size_t f = 0; f < nf; ++f) has_frames[gt.category_of(f)] = true;
  for (MatchedRun& run : runs)
    for (std::size_t c = 0; c < nc; ++c)
      if (!has_frames[c]) run.summary.covered[c] = true;
  // Missing frames: every later frame of every tracklet of a covered category needs a record.
  // Only the frames of a recorded failure (or any, with allow_missing) may be missing.
  for (MatchedRun& run : runs) {
    long missing = 0, unexcused = 0;
    long first_unexcused = -1;
    const std::string label = run.summary.key.label();
    int excused_tracklet = -1, checked_tracklet = -1;
    for (std::size_t f = 0; f < nf; ++f) {
      if (run.slot[f] || gt.frame_in_tracklet(f) == 0 || !run.summary.covered[gt.category_of(f)]) continue;
      ++missing;
      if (config.allow_missing) continue;
      const int t = gt.tracklet_of(f);
      if (t != checked_tracklet) {
        checked_tracklet = t;
        excused_tracklet = config.failed.count({label, gt.gt().tracklets[static_cast<std::size_t>(t)].token.str()}) ? t : -1;
      }
      if (t == excused_tracklet) continue;
      if (first_unexcused < 0) first_unexcused = static_cast<long>(f);
      ++unexcused;
    }
    if (unexcused > 0) {
      std::string files;
      for (const auto& file : run.summary.files) files += (files.empty() ? "" : ", ") + file;
      const std::string problem = std::to_string(unexcused) + " frame(s) missing" +
                                  (config.failed.empty() ? std::string() : " outside the recorded failures") + ", the first: " +
                                  gt.describe_frame(static_cast<std::size_t>(first_unexcused));
      if (config.failed.empty()) throw MissingFramesError(files, label, problem);
      throw InputError(files, label, problem);
    }
    run.summary.missing_frames = missing;
    // The run's variables, when constant.
    int vars = -1;
    const TrackRecordSet* vars_set = nullptr;
    bool constant = true;
    for (std::size_t f = 0; f < nf && constant; ++f) {
      if (!run.slot[f]) continue;
      const VarSet& v = run.slot_set[f]->var_sets[run.slot[f]->vars];
      if (vars < 0) {
        vars = run.slot[f]->vars;
        vars_set = run.slot_set[f];
      } else if (v != vars_set->var_sets[vars]) {
        constant = false;
      }
    }
    if (constant && vars_set) run.summary.vars = vars_set->var_sets[vars];
  }
  return runs;
}

// Levels (thresholds passed) of every frame of one run: the per-frame quantities.
struct FrameLevels {
  std::vector<std::uint8_t> overlap, error;
  std::vector<std::uint8_t> scored;  ///< 1 when the frame counts for this run
};

FrameLevels score_run(const GroundTruthIndex& gt, const std::vector<PreparedBox>& gt_boxes, const MatchedRun& run,
                      const EvalConfig& config) {
  const std::size_t nf = gt.num_frames();
  FrameLevels lv;
  lv.overlap.assign(nf, 0);
  lv.error.assign(nf, 0);
  lv.scored.assign(nf, 0);
  auto body = [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t f = r.begin(); f != r.end(); ++f) {
      if (!run.summary.covered[gt.category_of(f)]) continue;
      lv.scored[f] = 1;
      if (gt.frame_in_tracklet(f) == 0) {  // the given first frame: overlap 1, error 0
        lv.overlap[f] = static_cast<std::uint8_t>(overlap_level(1.0));
        lv.error[f] = static_cast<std::uint8_t>(error_level(0.0));
      } else if (!run.slot[f]) {  // allowed missing frame: overlap 0, error infinity
        lv.overlap[f] = static_cast<std::uint8_t>(overlap_level(0.0));
        lv.error[f] = static_cast<std::uint8_t>(error_level(std::numeric_limits<double>::infinity()));
      } else {
        const PreparedBox pred = PreparedBox::from(run.slot[f]->box);
        lv.overlap[f] = static_cast<std::uint8_t>(overlap_level(overlap(gt_boxes[f], pred, config.overlap_mode)));
        lv.error[f] = static_cast<std::uint8_t>(error_level(center_error(gt_boxes[f], pred, config.error_mode)));
      }
    }
  };
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nf, std::max<std::size_t>(1, config.grain)), body);
  return lv;
}

// Accumulate: every scored frame of every run adds to the cell (row_of(run, frame), category).
template <typename RowOf>
void accumulate(ResultTable& table, const GroundTruthIndex& gt, const std::vector<FrameLevels>& levels, RowOf row_of) {
  for (std::size_t r = 0; r < levels.size(); ++r) {
    for (std::size_t f = 0; f < gt.num_frames(); ++f) {
      if (!levels[r].scored[f]) continue;
      const int row = row_of(static_cast<int>(r), f);
      if (row < 0) continue;
      table.rows[row].cells[gt.category_of(f)].add_levels(levels[r].overlap[f], levels[r].error[f]);
    }
  }
}

ResultRow empty_row(std::string label, int run, std::string bucket, std::size_t nc, const std::vector<bool>& covered) {
  ResultRow row;
  row.label = std::move(label);
  row.run = run;
  row.bucket = std::move(bucket);
  row.cells.assign(nc, OpeCounts{});
  row.covered = covered;
  return row;
}

void mark_floor_rows(ResultTable& table, const std::vector<RunSummary>& runs) {
  for (ResultRow& row : table.rows) row.floor = row.run >= 0 && runs[row.run].floor;
}

}  // namespace

EvalResult evaluate(const GroundTruthIndex& gt, const std::vector<TrackRecordSet>& predictions, const EvalConfig& config) {
  // Edges finite, non-negative, strictly increasing (NaN would put every frame in "< nan").
  contracts::check_breakdowns(config.breakdowns, "", "breakdowns");

  const GroundTruth& g = gt.gt();
  const std::size_t nc = g.categories.size();
  EvalResult res;
  res.config = config;
  res.categories = g.categories;
  res.protocol_lines = g.protocol_lines;
  res.gt_frames.assign(nc, 0);
  res.gt_tracklets.assign(nc, 0);
  for (std::size_t t = 0; t < g.tracklets.size(); ++t) {
    res.gt_frames[gt.tracklet_category(static_cast<int>(t))] += static_cast<long>(g.tracklets[t].frames.size());
    ++res.gt_tracklets[gt.tracklet_category(static_cast<int>(t))];
  }

  // The floor rows are one more record set, built from the ground truth and matched last.
  std::vector<const TrackRecordSet*> sets;
  for (const TrackRecordSet& set : predictions) {
    if (config.floors)
      for (const RunKey& key : set.runs)
        if (key.variant.empty() && is_floor_label(key.tracker))
          throw InputError(set.file, "run " + key.label(), "this name is reserved for a floor row (--floors)");
    sets.push_back(&set);
  }
  TrackRecordSet floor_set;
  if (config.floors) {
    floor_set = floor_predictions(g);
    sets.push_back(&floor_set);
  }
  std::vector<MatchedRun> runs = match(gt, sets, config);
  if (config.floors)
    for (MatchedRun& run : runs) run.summary.floor = run.summary.key.variant.empty() && is_floor_label(run.summary.key.tracker);

  // Per-frame quantities, in parallel (each frame writes its own slot: thread count cannot matter).
  std::vector<PreparedBox> gt_boxes(gt.num_frames());
  std::vector<FrameLevels> levels(runs.size());
  tbb::task_arena arena(config.threads > 0 ? config.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, gt.num_frames(), std::max<std::size_t>(1, config.grain)), [&](const auto& r) {
      for (std::size_t f = r.begin(); f != r.end(); ++f) gt_boxes[f] = PreparedBox::from(gt.frame(f).box);
    });
    for (std::size_t r = 0; r < runs.size(); ++r) levels[r] = score_run(gt, gt_boxes, runs[r], config);
  });
  for (const auto& run : runs) res.runs.push_back(run.summary);
  const int nr = static_cast<int>(runs.size());

  // Each tracklet's motion (eval/drift.hpp), for the motion breakdown and the drift diagnostics
  // of every run.
  std::vector<char> tracklet_static(g.tracklets.size());
  res.drift.threshold_m = config.breakdowns.static_threshold_m;
  for (std::size_t i = 0; i < g.tracklets.size(); ++i) {
    tracklet_static[i] = is_static_tracklet(g.tracklets[i], config.breakdowns.static_threshold_m) ? 1 : 0;
    res.drift.tracklets[tracklet_static[i] ? kStatic : kMoving] += 1;
    res.drift.max_frame = std::max(res.drift.max_frame, static_cast<int>(g.tracklets[i].frames.size()) - 1);
  }
  res.drift.runs.resize(runs.size());
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, runs.size(), [&](std::size_t r) {
      res.drift.runs[r] =
          drift_of_run(gt, runs[r].slot, runs[r].summary.covered, tracklet_static, res.drift.max_frame, config.error_mode);
      res.drift.runs[r].run = static_cast<int>(r);
    });
  });

  // Main table (paper Table I): rows = runs, columns = categories.
  {
    ResultTable t{"main", "Success / Precision by category", "", {}, TableKind::main, nullptr, ""};
    for (int r = 0; r < nr; ++r) t.rows.push_back(empty_row(runs[r].summary.key.label(), r, "", nc, runs[r].summary.covered));
    mark_floor_rows(t, res.runs);
    accumulate(t, gt, levels, [](int r, std::size_t) { return r; });
    res.tables.push_back(std::move(t));
  }
  // The bucketed breakdowns (eval/breakdowns.hpp): rows = runs x buckets, one loop for all.
  for (const Breakdown& b : breakdowns()) {
    const auto labels = b.labels(config);
    if (labels.empty()) continue;
    const int nb = static_cast<int>(labels.size());
    ResultTable t{b.id, b.title, b.bucket_header, {}, TableKind::breakdown, &b, ""};
    std::vector<int> run_row(nr, -1);
    for (int r = 0; r < nr; ++r) {
      if (b.has_rows && !b.has_rows(runs[r].summary)) continue;
      run_row[r] = static_cast<int>(t.rows.size());
      for (int k = 0; k < nb; ++k) t.rows.push_back(empty_row(runs[r].summary.key.label(), r, labels[k], nc, runs[r].summary.covered));
    }
    if (t.rows.empty()) continue;
    mark_floor_rows(t, res.runs);
    accumulate(t, gt, levels, [&](int r, std::size_t f) {
      if (run_row[r] < 0) return -1;
      const int k = b.bucket({g.tracklets[gt.tracklet_of(f)], gt.frame(f), runs[r].slot[f],
                              tracklet_static[static_cast<std::size_t>(gt.tracklet_of(f))] != 0},
                             config);
      return k < 0 ? -1 : run_row[r] + k;
    });
    res.tables.push_back(std::move(t));
  }
  // Experiment variables: one row per value, pooled over every run (and frame) carrying it. A frame
  // without a record (a first frame) takes the variables of its tracklet's first record.
  {
    std::vector<std::vector<const VarSet*>> tracklet_vars(nr, std::vector<const VarSet*>(g.tracklets.size(), nullptr));
    std::set<std::string> names;
    for (int r = 0; r < nr; ++r) {
      for (std::size_t f = 0; f < gt.num_frames(); ++f) {
        const TrackRecord* rec = runs[r].slot[f];
        if (!rec) continue;
        const VarSet& v = runs[r].slot_set[f]->var_sets[rec->vars];
        for (const auto& [n, _] : v) names.insert(n);
        auto& first = tracklet_vars[r][gt.tracklet_of(f)];
        if (!first) first = &v;
      }
    }
    std::vector<std::string> wanted = config.breakdowns.variables.empty() ? std::vector<std::string>(names.begin(), names.end())
                                                                    : config.breakdowns.variables;
    for (const std::string& name : wanted) {
      if (!names.count(name))
        throw InputError("", "variables." + name, "no prediction record has the variable '" + name + "'");
      auto value_of = [&](int r, std::size_t f) -> const std::string* {
        const TrackRecord* rec = runs[r].slot[f];
        const VarSet* v = rec ? &runs[r].slot_set[f]->var_sets[rec->vars] : tracklet_vars[r][gt.tracklet_of(f)];
        if (!v) return nullptr;
        for (const auto& [n, val] : *v)
          if (n == name) return &val;
        return nullptr;
      };
      std::vector<std::string> values;
      std::vector<std::set<int>> runs_of_value;
      std::map<std::string, int> index;
      {
        std::set<std::string> seen;
        for (int r = 0; r < nr; ++r)
          for (std::size_t f = 0; f < gt.num_frames(); ++f)
            if (const std::string* v = value_of(r, f)) seen.insert(*v);
        values.assign(seen.begin(), seen.end());
        std::sort(values.begin(), values.end(), value_less);
        for (std::size_t i = 0; i < values.size(); ++i) index[values[i]] = static_cast<int>(i);
      }
      runs_of_value.assign(values.size(), {});
      std::vector<std::vector<int>> row_of_frame_value(nr);  // cache: value index per frame
      for (int r = 0; r < nr; ++r) {
        row_of_frame_value[r].assign(gt.num_frames(), -1);
        for (std::size_t f = 0; f < gt.num_frames(); ++f)
          if (const std::string* v = value_of(r, f)) {
            row_of_frame_value[r][f] = index[*v];
            runs_of_value[index[*v]].insert(r);
          }
      }
      ResultTable t{"var:" + name, "By experiment variable '" + name + "' (pooled over the runs that have each value)", name,
                    {}, TableKind::variable, nullptr, name};
      for (std::size_t i = 0; i < values.size(); ++i) {
        std::vector<bool> covered(nc, true);
        std::string note;
        for (int r : runs_of_value[i]) {
          for (std::size_t c = 0; c < nc; ++c) covered[c] = covered[c] && runs[r].summary.covered[c];
          note += (note.empty() ? "" : ", ") + runs[r].summary.key.label();
        }
        ResultRow row = empty_row(name + " = " + values[i], -1, values[i], nc, covered);
        row.note = note;
        t.rows.push_back(std::move(row));
      }
      accumulate(t, gt, levels, [&](int r, std::size_t f) { return row_of_frame_value[r][f]; });
      res.tables.push_back(std::move(t));
    }
  }
  // Per tracklet: one row per run and tracklet of a covered category.
  {
    ResultTable t{"tracklet", "Per tracklet", "Tracklet", {}, TableKind::tracklet, nullptr, ""};
    std::vector<std::vector<int>> row_of(nr, std::vector<int>(g.tracklets.size(), -1));
    for (int r = 0; r < nr; ++r) {
      for (std::size_t i = 0; i < g.tracklets.size(); ++i) {
        const int c = gt.tracklet_category(static_cast<int>(i));
        if (!runs[r].summary.covered[c]) continue;
        std::vector<bool> covered(nc, false);
        covered[c] = true;
        row_of[r][i] = static_cast<int>(t.rows.size());
        t.rows.push_back(empty_row(runs[r].summary.key.label(), r, g.tracklets[i].token.str(), nc, covered));
        res.tracklet_scene.push_back(g.tracklets[i].scene);
        res.tracklet_range.push_back(g.tracklets[i].initial_range);
      }
    }
    mark_floor_rows(t, res.runs);
    accumulate(t, gt, levels, [&](int r, std::size_t f) { return row_of[r][gt.tracklet_of(f)]; });
    res.tracklets = std::move(t);
  }

  if (config.floors)
    res.notes.push_back(
        "Floor rows (in italics, never marked best) are computed from the ground truth alone: 'floor: first box kept' "
        "predicts the first GT box in every frame; 'oracle: constant velocity of GT boxes 0 and 1' extrapolates the first "
        "two GT boxes (x, y, z, yaw; by timestamp) and is an oracle because it uses the second GT box");
  for (const auto& run : res.runs) {
    std::string uncovered;
    for (std::size_t c = 0; c < nc; ++c)
      if (!run.covered[c]) uncovered += (uncovered.empty() ? "" : ", ") + g.categories[c];
    if (!uncovered.empty())
      res.notes.push_back(run.key.label() + ": no predictions for " + uncovered + " (shown as -; its Mean is -)");
    if (run.missing_frames > 0)
      res.notes.push_back(run.key.label() + ": " + std::to_string(run.missing_frames) + " missing frame(s) counted as overlap 0 / error infinity" +
                          (config.allow_missing ? " (--allow-missing)" : " (the frames of its failed tracklets)"));
  }
  return res;
}

}  // namespace sot::eval

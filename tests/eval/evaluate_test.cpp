// The engine on hand-built ground truth: GT scored against itself, breakdowns, error paths,
// determinism over thread counts.
#include <gtest/gtest.h>

#include <cmath>

#include "eval/evaluate.hpp"
#include "src/core/error.hpp"
#include "tests/support/input_error.hpp"

namespace {

using namespace sot::eval;

// Two categories; tracklet i has 3 + i frames moving along x; ranges 10 m and 40 m alternate.
GroundTruth make_gt(int tracklets = 6) {
  GroundTruth gt;
  gt.categories = {"Car", "Pedestrian"};
  gt.protocol_lines = {"hand-made ground truth"};
  for (int i = 0; i < tracklets; ++i) {
    GtTracklet t;
    t.token = sot::make_token("instance", i);
    t.category = i % 3 == 2 ? "Pedestrian" : "Car";
    t.scene = "scene-" + std::to_string(i);
    t.initial_range = i % 2 ? 40.0 : 10.0;
    for (int f = 0; f < 3 + i; ++f) {
      GtFrame fr;
      fr.sample_token = sot::make_token("sample", i * 100 + f);
      fr.box = sot::Box::from_yaw({100.0 + f * 1.3, -20.0 + i, 1.0}, {1.9, 4.5, 1.6}, 0.1 * i + 0.01 * f);
      fr.num_points = (i * 37 + f * 61) % 500;
      t.frames.push_back(fr);
    }
    gt.tracklets.push_back(std::move(t));
  }
  return gt;
}

// Predictions = GT (every frame), under one tracker; `shift` moves every non-first box along x.
TrackRecordSet predictions_from(const GroundTruth& gt, const std::string& tracker, double shift = 0.0,
                               bool with_first = true, sot::eval::VarSet vars = {}) {
  TrackRecordSet set;
  set.file = tracker + ".jsonl";
  set.runs = {{tracker, ""}};
  if (!vars.empty()) set.var_sets.push_back(vars);
  int line = 0;
  for (const auto& t : gt.tracklets) {
    for (std::size_t f = 0; f < t.frames.size(); ++f) {
      if (f == 0 && !with_first) continue;
      TrackRecord r;
      r.tracklet = t.token;
      r.sample = t.frames[f].sample_token;
      r.box = t.frames[f].box;
      if (f > 0) r.box.center.x() += shift;
      r.line = ++line;
      r.vars = vars.empty() ? 0 : 1;
      r.num_points_with_cues = t.frames[f].num_points + 100;
      set.records.push_back(r);
    }
  }
  return set;
}

const ResultTable& table(const EvalResult& r, const std::string& id) {
  for (const auto& t : r.tables)
    if (t.id == id) return t;
  throw std::runtime_error("no table " + id);
}

TEST(Evaluate, GroundTruthAgainstItselfIs100) {
  const GroundTruth gt = make_gt();
  const GroundTruthIndex index(gt);
  for (bool with_first : {true, false}) {
    const EvalResult r = evaluate(index, {predictions_from(gt, "gt", 0.0, with_first)}, {});
    const ResultRow& row = table(r, "main").rows.at(0);
    for (const auto& cell : row.cells) {
      const auto s = finalize(cell);
      ASSERT_TRUE(s);
      EXPECT_EQ(s->success, 100.0);
      EXPECT_EQ(s->precision, 100.0);
    }
    EXPECT_EQ(row.mean().frames, static_cast<long>(index.num_frames()));
    EXPECT_EQ(finalize(row.mean())->success, 100.0);
  }
}

TEST(Evaluate, KnownShiftGivesKnownScores) {
  // Shift 2.25 m along x: error 2.25 > 2 m fails every precision threshold; the first frame passes
  // all. Overlap of a yawed 4.5 m box shifted by 2.25 m is < 0.5 but > 0.
  const GroundTruth gt = make_gt(1);  // 3 frames
  const GroundTruthIndex index(gt);
  const EvalResult r = evaluate(index, {predictions_from(gt, "shifted", 2.25)}, {});
  const auto s = finalize(table(r, "main").rows[0].cells[0]);
  // precision curve: 1/3 everywhere -> 100/3
  EXPECT_NEAR(s->precision, 100.0 / 3.0, 1e-9);
  for (int f = 1; f < 3; ++f) {
    const double o = overlap(gt.tracklets[0].frames[f].box,
                             [&] { auto b = gt.tracklets[0].frames[f].box; b.center.x() += 2.25; return b; }(),
                             OverlapMode::reference);
    EXPECT_GT(o, 0.3);
    EXPECT_LT(o, 0.5);
  }
  EXPECT_EQ(s->success_curve[0], 1.0);
  EXPECT_NEAR(s->success_curve[20], 1.0 / 3.0, 1e-15);
}

TEST(Evaluate, BreakdownsSumToTheMainTable) {
  const GroundTruth gt = make_gt(9);
  const GroundTruthIndex index(gt);
  const EvalResult r = evaluate(index, {predictions_from(gt, "a", 0.4, true, {{"cues", "on"}}),
                                        predictions_from(gt, "b", 0.9, true, {{"cues", "off"}})}, {});
  const auto& main = table(r, "main");
  ASSERT_EQ(main.rows.size(), 2u);
  for (const std::string id : {"range", "density", "density_cues"}) {
    const auto& t = table(r, id);
    for (int run = 0; run < 2; ++run) {
      OpeCounts sum;
      for (const auto& row : t.rows)
        if (row.run == run) sum += row.mean();
      EXPECT_EQ(sum, main.rows[run].mean()) << id;
    }
  }
  // The bucketed tables are the entries of breakdowns(), in list order, after the main table.
  ASSERT_EQ(breakdowns().size(), 4u);
  for (std::size_t k = 0; k < breakdowns().size(); ++k) {
    const ResultTable& t = r.tables.at(1 + k);
    EXPECT_EQ(t.kind, TableKind::breakdown);
    EXPECT_EQ(t.breakdown, &breakdowns()[k]);
    EXPECT_EQ(t.id, breakdowns()[k].id);
  }
  EXPECT_EQ(table(r, "main").kind, TableKind::main);
  EXPECT_EQ(r.tracklets.kind, TableKind::tracklet);
  const auto& vars = table(r, "var:cues");
  EXPECT_EQ(vars.kind, TableKind::variable);
  EXPECT_EQ(vars.variable, "cues");
  ASSERT_EQ(vars.rows.size(), 2u);
  EXPECT_EQ(vars.rows[0].label, "cues = off");
  EXPECT_EQ(vars.rows[0].mean(), main.rows[1].mean());
  EXPECT_EQ(vars.rows[1].mean(), main.rows[0].mean());
  // Per tracklet rows sum to the categories.
  OpeCounts car;
  for (const auto& row : r.tracklets.rows)
    if (row.run == 0) car += row.cells[0];
  EXPECT_EQ(car, main.rows[0].cells[0]);
  // Range buckets: tracklets alternate 10 m / 40 m.
  const auto& range = table(r, "range");
  EXPECT_EQ(range.rows[0].bucket, "< 30 m");
  EXPECT_EQ(range.rows[1].bucket, ">= 30 m");
  long near = 0;
  for (std::size_t i = 0; i < gt.tracklets.size(); i += 2) near += static_cast<long>(gt.tracklets[i].frames.size());
  EXPECT_EQ(range.rows[0].mean().frames, near);
}

TEST(Evaluate, BreakdownsSwitchOffByConfigAndRunsWithoutCueCounts) {
  const GroundTruth gt = make_gt(4);
  const GroundTruthIndex index(gt);
  auto no_cues = predictions_from(gt, "b", 0.2);
  for (auto& rec : no_cues.records) rec.num_points_with_cues = -1;
  EvalConfig config;
  config.breakdowns.range_edges.clear();
  const EvalResult r = evaluate(index, {predictions_from(gt, "a", 0.1), no_cues}, config);
  std::vector<std::string> ids;
  for (const auto& t : r.tables) ids.push_back(t.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"main", "density", "density_cues", "motion"}));
  // Only run "a" gives cue counts: the with-cues table has its rows only.
  for (const auto& row : table(r, "density_cues").rows) EXPECT_EQ(row.run, 0);
  const EvalResult none = evaluate(index, {no_cues}, config);
  EXPECT_EQ(none.tables.size(), 3u);  // main, density, motion: no run gives cue counts
}

TEST(Evaluate, BucketRules) {
  EXPECT_EQ(density_bucket(49, {50, 300}), 0);
  EXPECT_EQ(density_bucket(50, {50, 300}), 1);
  EXPECT_EQ(density_bucket(300, {50, 300}), 1);
  EXPECT_EQ(density_bucket(301, {50, 300}), 2);
  EXPECT_EQ(density_bucket_labels({50, 300}), (std::vector<std::string>{"< 50 pts", "50-300 pts", "> 300 pts"}));
  EXPECT_EQ(range_bucket(29.999, {30}), 0);
  EXPECT_EQ(range_bucket(30.0, {30}), 1);
  EXPECT_EQ(range_bucket_labels({20, 40}), (std::vector<std::string>{"< 20 m", "20-40 m", ">= 40 m"}));
}

TEST(Evaluate, SameNumbersOnOneAndManyThreads) {
  // 30 tracklets = 525 frames; with a grain of 7 frames that is 75 tasks, so 2 threads really
  // split the frames (the default grain of 4,096 would give one task). Varying shifts give frames
  // at many levels, so a frame written to the wrong slot changes the cells.
  const GroundTruth gt = make_gt(30);
  const GroundTruthIndex index(gt);
  ASSERT_EQ(index.num_frames(), 525u);
  auto preds = predictions_from(gt, "a", 0.0);
  for (std::size_t i = 0; i < preds.records.size(); ++i) preds.records[i].box.center.x() += 0.05 * static_cast<double>(i % 41);
  EvalConfig one;
  one.threads = 1;
  const EvalResult a = evaluate(index, {preds}, one);
  for (int threads : {2}) {
    EvalConfig many;
    many.threads = threads;
    many.grain = 7;
    const EvalResult b = evaluate(index, {preds}, many);
    ASSERT_EQ(a.tables.size(), b.tables.size());
    for (std::size_t t = 0; t < a.tables.size(); ++t) {
      ASSERT_EQ(a.tables[t].rows.size(), b.tables[t].rows.size());
      for (std::size_t r = 0; r < a.tables[t].rows.size(); ++r) EXPECT_EQ(a.tables[t].rows[r].cells, b.tables[t].rows[r].cells);
    }
    ASSERT_EQ(a.tracklets.rows.size(), b.tracklets.rows.size());
    for (std::size_t r = 0; r < a.tracklets.rows.size(); ++r) EXPECT_EQ(a.tracklets.rows[r].cells, b.tracklets.rows[r].cells);
  }
  // The shifts spread the frames over many overlap levels (the comparison is not of constant cells).
  int levels = 0;
  for (auto n : a.tables[0].rows[0].mean().overlap_hist) levels += n > 0;
  EXPECT_GE(levels, 8);
}

std::string error_of(const GroundTruthIndex& index, const std::vector<TrackRecordSet>& sets, EvalConfig config = {}) {
  return sot::testing::input_error_of([&] { evaluate(index, sets, config); });
}

TEST(Evaluate, BadPredictionsAreErrorsNamingTheLine) {
  const GroundTruth gt = make_gt(3);
  const GroundTruthIndex index(gt);
  const auto t0 = gt.tracklets[0].token.str();
  {
    auto p = predictions_from(gt, "x");
    p.records.push_back(p.records[1]);
    p.records.back().line = 99;
    EXPECT_EQ(error_of(index, {p}), "x.jsonl: line 99: duplicate frame for x: tracklet " + t0 + " frame 1 (sample " +
                                        gt.tracklets[0].frames[1].sample_token.str() + ") is also on line 2");
  }
  {
    auto p = predictions_from(gt, "x");
    p.records[4].tracklet = sot::make_token("nobody", 1);
    EXPECT_EQ(error_of(index, {p}), "x.jsonl: line 5: unknown tracklet token " + sot::make_token("nobody", 1).str() +
                                        " (not a tracklet of the evaluated split and categories)");
    p = predictions_from(gt, "x");
    p.records[0].sample = sot::make_token("sample", 999);
    EXPECT_EQ(error_of(index, {p}), "x.jsonl: line 1: sample " + sot::make_token("sample", 999).str() +
                                        " is not a frame of tracklet " + t0);
  }
  {
    auto p = predictions_from(gt, "x");
    p.records[2].box.wlh.y() = -1.0;
    EXPECT_NE(error_of(index, {p}).find("x.jsonl: line 3 (tracklet " + t0 + " frame 2 (sample "), std::string::npos);
  }
  {
    auto p = predictions_from(gt, "x");
    p.records.erase(p.records.begin() + 2);  // tracklet 0 frame 2
    const std::string msg = error_of(index, {p});
    // The engine names no option: the caller that can count missing frames says how (scoring.cpp).
    EXPECT_EQ(msg, "x.jsonl: x: 1 frame(s) missing, the first: tracklet " + t0 + " frame 2 (sample " +
                       gt.tracklets[0].frames[2].sample_token.str() + ")");
    EXPECT_THROW(evaluate(index, {p}, {}), MissingFramesError);
    EvalConfig allow;
    allow.allow_missing = true;
    const EvalResult r = evaluate(index, {p}, allow);
    EXPECT_EQ(r.runs[0].missing_frames, 1);
    ASSERT_EQ(r.notes.size(), 1u);
    // The missing frame: overlap 0 (passes t = 0 only), error infinity (passes nothing).
    const auto s = finalize(r.tables[0].rows[0].cells[0]);
    EXPECT_LT(s->success, 100.0);
    const long n = r.tables[0].rows[0].cells[0].frames;
    EXPECT_NEAR(s->precision, 100.0 * static_cast<double>(n - 1) / static_cast<double>(n), 1e-9);
  }
}

// A run's recorded failures excuse their own tracklets' frames, and nothing else: once one tracklet
// failed, a frame missing from another one is still an error.
TEST(Evaluate, OnlyTheFramesOfRecordedFailuresMayBeMissing) {
  const GroundTruth gt = make_gt(3);
  const GroundTruthIndex index(gt);
  const auto t0 = gt.tracklets[0].token.str(), t1 = gt.tracklets[1].token.str();
  auto p = predictions_from(gt, "x");
  // tracklet 0 failed: none of its records; tracklet 1 lost one frame without a failure
  std::erase_if(p.records, [&](const TrackRecord& r) { return r.tracklet.str() == t0; });
  const auto it = std::find_if(p.records.begin(), p.records.end(), [&](const TrackRecord& r) {
    return r.tracklet.str() == t1 && r.sample == gt.tracklets[1].frames[3].sample_token;
  });
  ASSERT_NE(it, p.records.end());
  auto lost = p;
  lost.records.erase(lost.records.begin() + (it - p.records.begin()));
  EvalConfig failed;
  failed.failed = {{"x", t0}};
  EXPECT_EQ(error_of(index, {lost}, failed), "x.jsonl: x: 1 frame(s) missing outside the recorded failures, the first: tracklet " + t1 +
                                               " frame 3 (sample " + gt.tracklets[1].frames[3].sample_token.str() + ")");
  // a failure of another run excuses nothing of this one
  EvalConfig other;
  other.failed = {{"y", t0}};
  EXPECT_NE(error_of(index, {p}, other).find("frame(s) missing outside the recorded failures, the first: tracklet " + t0), std::string::npos);
  // the failed tracklet alone: its later frames count as overlap 0 / error infinity
  const EvalResult r = evaluate(index, {p}, failed);
  EXPECT_EQ(r.runs[0].missing_frames, static_cast<long>(gt.tracklets[0].frames.size()) - 1);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes.back().find("(the frames of its failed tracklets)"), std::string::npos) << r.notes.back();
}

TEST(Evaluate, UnpredictedCategoryIsNotCovered) {
  const GroundTruth gt = make_gt(6);
  const GroundTruthIndex index(gt);
  auto p = predictions_from(gt, "cars-only");
  std::erase_if(p.records, [&](const TrackRecord& r) { return index.find_tracklet(r.tracklet) % 3 == 2; });
  const EvalResult r = evaluate(index, {p}, {});
  const auto& row = r.tables[0].rows[0];
  EXPECT_TRUE(row.covered[0]);
  EXPECT_FALSE(row.covered[1]);
  EXPECT_FALSE(row.mean_covered());
  EXPECT_EQ(row.cells[1].frames, 0);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_EQ(r.notes[0], "cars-only: no predictions for Pedestrian (shown as -; its Mean is -)");
}

TEST(Evaluate, DegenerateGroundTruthIsAnError) {
  GroundTruth gt = make_gt(2);
  gt.tracklets[1].frames[2].box.wlh.z() = 0.0;
  try {
    GroundTruthIndex index(gt);
    FAIL();
  } catch (const sot::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tracklet " + gt.tracklets[1].token.str() + " frame 2"), std::string::npos);
  }
}

}  // namespace

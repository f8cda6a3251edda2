// The floor rows (eval/floors.hpp): hand-computed scores, the constant-velocity oracle's boxes by
// timestamp and by frame index, their place in the tables (main, range, density; not in the
// variable tables), never marked best, and the reserved names.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "eval/evaluate.hpp"
#include "eval/floors.hpp"
#include "eval/report.hpp"
#include "eval/report_model.hpp"
#include "src/core/error.hpp"
#include "tests/support/shifted_run.hpp"

namespace {

using namespace sot::eval;

// One Car tracklet of 3 frames, 2 x 4 x 1.5 m, yaw 0, moving 0.62 m per frame along its length:
// x = 0, 0.62, 1.24 (2 * 0.62 is exact in binary, so the oracle's frame 2 is bitwise the GT box).
GroundTruth straight_car() {
  GroundTruth gt;
  gt.categories = {"Car"};
  GtTracklet t;
  t.token = sot::make_token("inst", 1);
  t.category = "Car";
  t.initial_range = 10;
  for (int f = 0; f < 3; ++f)
    t.frames.push_back({sot::make_token("smp", f), sot::Box::from_yaw({0.62 * f, 5.0, 1.0}, {2, 4, 1.5}, 0.0), 40});
  gt.tracklets.push_back(t);
  return gt;
}

const ResultRow& row_of(const ResultTable& t, const std::string& label) {
  for (const auto& r : t.rows)
    if (r.label == label) return r;
  throw std::runtime_error("no row " + label);
}

TEST(Floors, FirstBoxKeptHasHandComputedScores) {
  const GroundTruth gt = straight_car();
  const GroundTruthIndex index(gt);
  EvalConfig config;
  config.floors = true;
  const EvalResult r = evaluate(index, {}, config);
  ASSERT_EQ(r.runs.size(), 2u);
  EXPECT_TRUE(r.runs[0].floor);
  EXPECT_TRUE(r.runs[1].floor);
  // Frame 1: IoU = 3.38 / 4.62 = 0.7316 (passes t <= 0.70: 15 of 21), error 0.62 m (passes d >= 0.7: 14).
  // Frame 2: IoU = 2.76 / 5.24 = 0.5267 (t <= 0.50: 11), error 1.24 m (d >= 1.3: 8). Frame 0: all 21.
  // Success = 100 / 20 * (47/3 - (1 + 1/3) / 2) = 75; Precision = 100 / 2 * 0.1 * (43/3 - (1/3 + 1) / 2) = 68.33.
  const auto s = finalize(row_of(r.tables[0], "floor: first box kept").cells[0]);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->success, 75.0, 1e-9);
  EXPECT_NEAR(s->precision, 5.0 * 41.0 / 3.0, 1e-9);
  // The oracle extrapolates exactly on a constant-velocity tracklet: every frame passes everything.
  const auto o = finalize(row_of(r.tables[0], "oracle: constant velocity of GT boxes 0 and 1").cells[0]);
  ASSERT_TRUE(o);
  EXPECT_EQ(o->success, 100.0);
  EXPECT_EQ(o->precision, 100.0);
}

TEST(Floors, OracleUsesTimestampsWhenGivenElseTheFrameIndex) {
  GtTracklet t;
  // Frames at 1.0, 1.5 and 2.5 s: box 1 is 1 m and 0.1 rad on from box 0, so frame 2 (twice the
  // time step) is 3 steps on by time, 2 by index.
  const std::int64_t stamps[] = {1000000, 1500000, 2500000};
  for (int f = 0; f < 3; ++f)
    t.frames.push_back({sot::make_token("s", f), sot::Box::from_yaw({10.0 + f, 2.0, 0.5 + 0.25 * f}, {1, 2, 1}, 0.1 + 0.1 * f), 5,
                        stamps[f]});
  const sot::Box by_time = floor_box(FloorKind::constant_velocity_oracle, t, 2);
  EXPECT_NEAR(by_time.center.x(), 13.0, 1e-12);
  EXPECT_NEAR(by_time.center.y(), 2.0, 1e-12);
  EXPECT_NEAR(by_time.center.z(), 1.25, 1e-12);
  EXPECT_NEAR(by_time.yaw(), 0.4, 1e-12);
  EXPECT_EQ(by_time.wlh, t.frames[0].box.wlh);
  for (auto& f : t.frames) f.timestamp_us = 0;  // not known: by frame index
  const sot::Box by_index = floor_box(FloorKind::constant_velocity_oracle, t, 2);
  EXPECT_NEAR(by_index.center.x(), 12.0, 1e-12);
  EXPECT_NEAR(by_index.yaw(), 0.3, 1e-12);
  // The first box floor is the first box, bitwise.
  const sot::Box kept = floor_box(FloorKind::first_box, t, 2);
  EXPECT_EQ(kept.center, t.frames[0].box.center);
  EXPECT_EQ(kept.orientation.coeffs(), t.frames[0].box.orientation.coeffs());
}

TEST(Floors, OracleYawTurnsTheShortWayAcrossPi) {
  GtTracklet t;
  // 3.0 rad then -3.0 rad: a turn of 2 pi - 6 = +0.2832 rad, not -6 rad.
  t.frames.push_back({sot::make_token("s", 0), sot::Box::from_yaw({0, 0, 0}, {1, 2, 1}, 3.0), 5});
  t.frames.push_back({sot::make_token("s", 1), sot::Box::from_yaw({0, 0, 0}, {1, 2, 1}, -3.0), 5});
  t.frames.push_back({sot::make_token("s", 2), sot::Box::from_yaw({0, 0, 0}, {1, 2, 1}, -3.0), 5});
  const double expected = std::remainder(3.0 + 2 * (2 * std::numbers::pi - 6.0), 2 * std::numbers::pi);
  EXPECT_NEAR(floor_box(FloorKind::constant_velocity_oracle, t, 2).yaw(), expected, 1e-12);
  // A one-frame tracklet has only its given first frame.
  GtTracklet one;
  one.frames.push_back(t.frames[0]);
  EXPECT_EQ(floor_box(FloorKind::constant_velocity_oracle, one, 0).center, one.frames[0].box.center);
}

// A run equal to the GT (perfect) plus the floors; `vars` on the run's records.
TrackRecordSet perfect(const GroundTruth& gt, const std::string& tracker, double dx) {
  TrackRecordSet s = sot::testing::shifted_run(gt, tracker, dx, "v");
  s.var_sets.push_back({{"cues", "on"}});
  for (TrackRecord& rec : s.records) {
    rec.vars = 1;
    rec.num_points_with_cues = 60;
  }
  return s;
}

TEST(Floors, RowsInMainRangeAndDensityTablesNotInVariablesNeverMarked) {
  const GroundTruth gt = straight_car();
  const GroundTruthIndex index(gt);
  EvalConfig config;
  config.floors = true;
  // Two runs worse than the floors (every later box 3 m and 3.5 m off along x), so that the floors
  // would take the marks if they were ranked.
  const EvalResult r = evaluate(index, {perfect(gt, "a", 3.0), perfect(gt, "b", 3.5)}, config);
  for (const char* id : {"main", "range", "density"}) {
    SCOPED_TRACE(id);
    const ResultTable* t = nullptr;
    for (const auto& x : r.tables)
      if (x.id == id) t = &x;
    ASSERT_NE(t, nullptr);
    std::set<int> floor_runs;
    for (const auto& row : t->rows)
      if (row.floor) floor_runs.insert(row.run);
    EXPECT_EQ(floor_runs, (std::set<int>{2, 3}));  // after the two runs
  }
  for (const auto& t : r.tables) {
    if (t.kind != TableKind::variable && t.id != "density_cues") continue;
    for (const auto& row : t.rows) EXPECT_EQ(row.note.find("floor"), std::string::npos) << t.id;
  }
  ReportOptions options;
  const auto tables = report::build_tables(r, options);
  const auto& main = tables.front();
  ASSERT_EQ(main.rows.size(), 4u);
  for (const auto& row : main.rows) {
    if (!row.floor) continue;
    for (const auto& v : row.values) {
      EXPECT_EQ(v.success_mark, report::Mark::none);
      EXPECT_EQ(v.precision_mark, report::Mark::none);
    }
  }
  EXPECT_EQ(main.rows[0].values[0].success_mark, report::Mark::best);  // a beats b; the floors are not ranked
  EXPECT_EQ(main.rows[1].values[0].success_mark, report::Mark::second);
  const std::string md = render_markdown(r, options);
  EXPECT_NE(md.find("| *floor: first box kept* |"), std::string::npos);
  EXPECT_NE(render_latex(r, options).find("\\midrule\n\\textit{floor: first box kept}"), std::string::npos);  // a block of their own
  EXPECT_NE(render_csv(r, options).find("main,floor,floor: first box kept,"), std::string::npos);
}

TEST(Floors, ARunNamedLikeAFloorIsAnError) {
  const GroundTruth gt = straight_car();
  const GroundTruthIndex index(gt);
  TrackRecordSet s = perfect(gt, "floor: first box kept", 0);
  s.runs[0].variant = "";
  EvalConfig config;
  config.floors = true;
  try {
    (void)evaluate(index, {s}, config);
    FAIL() << "expected an InputError";
  } catch (const sot::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("reserved for a floor row"), std::string::npos) << e.what();
  }
  config.floors = false;  // without floors the name is an ordinary run
  EXPECT_NO_THROW((void)evaluate(index, {s}, config));
}

}  // namespace

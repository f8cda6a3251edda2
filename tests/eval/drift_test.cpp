// The drift diagnostics (eval/drift.hpp) on hand-made tracklets with known errors: the static /
// moving split, the signed error along the heading and of the yaw, the medians and means by frame
// index, and how the reports show them.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include <nlohmann/json.hpp>

#include "eval/evaluate.hpp"
#include "eval/report.hpp"
#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

using namespace sot::eval;
namespace fs = std::filesystem;

constexpr double kDeg = std::numbers::pi / 180.0;

// Tracklet 0 parked (heading 90 deg, centre fixed), tracklet 1 parked with a 0.3 m wobble (still
// static at 0.5 m), tracklet 2 driving 2 m per frame along x. Four frames each.
GroundTruth drift_gt() {
  GroundTruth gt;
  gt.categories = {"Car"};
  gt.protocol_lines = {"hand-made drift ground truth"};
  for (int i = 0; i < 3; ++i) {
    GtTracklet t;
    t.token = sot::make_token("instance", i);
    t.category = "Car";
    t.scene = "scene-0";
    t.initial_range = 10;
    for (int f = 0; f < 4; ++f) {
      GtFrame fr;
      fr.sample_token = sot::make_token("sample", i * 10 + f);
      const double x = i == 2 ? 2.0 * f : (i == 1 && f == 2 ? 0.3 : 0.0);
      fr.box = sot::Box::from_yaw({x, 10.0 * i, 1.0}, {1.9, 4.5, 1.6}, i == 2 ? 0.0 : 90 * kDeg);
      fr.num_points = 100;
      t.frames.push_back(fr);
    }
    gt.tracklets.push_back(std::move(t));
  }
  return gt;
}

// A tracker that creeps forward along the object's heading by `step` m and turns by `yaw_step`
// per frame on static tracklets, and lags 1 m behind on the moving one.
TrackRecordSet creeping(const GroundTruth& gt, double step, double yaw_step) {
  TrackRecordSet set;
  set.file = "creep.jsonl";
  set.runs = {{"creep", ""}};
  int line = 0;
  for (std::size_t i = 0; i < gt.tracklets.size(); ++i) {
    const GtTracklet& t = gt.tracklets[i];
    for (std::size_t f = 1; f < t.frames.size(); ++f) {
      TrackRecord r;
      r.tracklet = t.token;
      r.sample = t.frames[f].sample_token;
      const sot::Box& g = t.frames[f].box;
      const double yaw = g.yaw();
      Eigen::Vector3d c = g.center;
      double pred_yaw = yaw;
      if (i < 2) {
        c += Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0) * step * static_cast<double>(f);
        pred_yaw += yaw_step * static_cast<double>(f);
      } else {
        c.x() -= 1.0;
      }
      r.box = sot::Box::from_yaw(c, g.wlh, pred_yaw);
      r.line = ++line;
      set.records.push_back(r);
    }
  }
  return set;
}

TEST(Drift, StaticMeansEveryCentreWithinTheThresholdOfTheFirst) {
  const GroundTruth gt = drift_gt();
  EXPECT_TRUE(is_static_tracklet(gt.tracklets[0], 0.5));
  EXPECT_TRUE(is_static_tracklet(gt.tracklets[1], 0.5));
  EXPECT_FALSE(is_static_tracklet(gt.tracklets[1], 0.3));  // the 0.3 m wobble reaches it
  EXPECT_FALSE(is_static_tracklet(gt.tracklets[2], 0.5));
}

TEST(Drift, CreepingForwardIsThePositiveErrorAlongTheHeading) {
  const GroundTruth gt = drift_gt();
  const GroundTruthIndex index(gt);
  const EvalResult r = evaluate(index, {creeping(gt, 0.1, 1.0 * kDeg)}, {});
  const DriftReport& d = r.drift;
  EXPECT_EQ(d.tracklets[kStatic], 2);
  EXPECT_EQ(d.tracklets[kMoving], 1);
  EXPECT_EQ(d.max_frame, 3);
  ASSERT_EQ(d.runs.size(), 1u);
  const DriftRun& x = d.runs[0];
  // Frames 1..3 of both static tracklets: 0.1 k m ahead, k deg turned -> means 0.2 m and 2 deg.
  EXPECT_NEAR(x.static_along_heading_mean_m, 0.2, 1e-9);
  EXPECT_NEAR(x.static_yaw_signed_mean_deg, 2.0, 1e-9);
  EXPECT_EQ(x.all[kStatic].frames, 6);
  EXPECT_EQ(x.all[kMoving].frames, 3);
  for (int k = 1; k <= 3; ++k) {
    const DriftCell& s = x.by_frame[kStatic][static_cast<std::size_t>(k)];
    EXPECT_EQ(s.frames, 2);
    EXPECT_NEAR(s.center_median_m, 0.1 * k, 1e-9);
    EXPECT_NEAR(s.center_mean_m, 0.1 * k, 1e-9);
    EXPECT_NEAR(s.yaw_median_deg, 1.0 * k, 1e-9);
    const DriftCell& m = x.by_frame[kMoving][static_cast<std::size_t>(k)];
    EXPECT_EQ(m.frames, 1);
    EXPECT_NEAR(m.center_median_m, 1.0, 1e-9);
    EXPECT_NEAR(m.yaw_median_deg, 0.0, 1e-9);
  }
  EXPECT_EQ(x.by_frame[kStatic][0].frames, 0);  // the given box is not a drift
  // Backwards is negative; the motion breakdown puts the frames in the same groups.
  const EvalResult back = evaluate(index, {creeping(gt, -0.1, -1.0 * kDeg)}, {});
  EXPECT_NEAR(back.drift.runs[0].static_along_heading_mean_m, -0.2, 1e-9);
  EXPECT_NEAR(back.drift.runs[0].static_yaw_signed_mean_deg, -2.0, 1e-9);
  bool found = false;
  for (const ResultTable& t : r.tables) {
    if (t.id != "motion") continue;
    found = true;
    ASSERT_EQ(t.rows.size(), 2u);
    EXPECT_EQ(t.rows[0].mean().frames, 8);  // 2 static tracklets x 4 frames (the first counts, as in Success)
    EXPECT_EQ(t.rows[1].mean().frames, 4);
  }
  EXPECT_TRUE(found);
}

TEST(Drift, MediansOfEvenCountsAverageTheMiddleTwo) {
  const GroundTruth gt = drift_gt();
  const GroundTruthIndex index(gt);
  TrackRecordSet set = creeping(gt, 0.0, 0.0);
  // Tracklet 0 frame 1: 0.4 m off sideways; tracklet 1 frame 1: exact -> median 0.2, mean 0.2.
  for (TrackRecord& rec : set.records)
    if (rec.tracklet == gt.tracklets[0].token && rec.sample == gt.tracklets[0].frames[1].sample_token) rec.box.center.x() += 0.4;
  const EvalResult r = evaluate(index, {set}, {});
  EXPECT_NEAR(r.drift.runs[0].by_frame[kStatic][1].center_median_m, 0.2, 1e-9);
  // Heading 90 deg: a shift along x is across the heading, not along it.
  EXPECT_NEAR(r.drift.runs[0].static_along_heading_mean_m, 0.0, 1e-9);
}

TEST(Drift, AThresholdThatIsNotPositiveIsAnError) {
  const GroundTruth gt = drift_gt();
  const GroundTruthIndex index(gt);
  for (double bad : {0.0, -1.0, std::nan("")}) {
    EvalConfig c;
    c.breakdowns.static_threshold_m = bad;
    EXPECT_THROW(evaluate(index, {creeping(gt, 0, 0)}, c), sot::InputError) << bad;
  }
}

TEST(Drift, EveryReportShowsIt) {
  const GroundTruth gt = drift_gt();
  const GroundTruthIndex index(gt);
  const EvalResult r = evaluate(index, {creeping(gt, 0.1, 1.0 * kDeg)}, {});
  const std::string md = render_markdown(r, {});
  EXPECT_NE(md.find("## Drift: error by frame index"), std::string::npos);
  EXPECT_NE(md.find("| creep | 6 | +0.20 | +2.00 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| creep | 0.10 / 1.00 | 0.20 / 1.00 | 0.30 / 1.00 |"), std::string::npos) << md;
  const std::string csv = render_drift_csv(r);
  EXPECT_NE(csv.find("creep,,0,static,3,2,0.3,0.3,3,3\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("creep,,0,moving,1,1,1,1,0,0\n"), std::string::npos) << csv;
  const auto j = nlohmann::json::parse(render_json(r, {}));
  ASSERT_TRUE(j.contains("drift"));
  EXPECT_EQ(j["drift"]["static_tracklets"], 2);
  EXPECT_NEAR(j["drift"]["runs"][0]["static_along_heading_mean_m"].get<double>(), 0.2, 1e-9);
  EXPECT_TRUE(j["drift"]["runs"][0]["static"]["by_frame"]["center_median_m"][0].is_null());
  EXPECT_NEAR(j["drift"]["runs"][0]["static"]["by_frame"]["center_median_m"][2].get<double>(), 0.2, 1e-9);
  const sot::testing::ScratchDir scratch("drift-test");
  const fs::path out = scratch.path() / "report";
  const auto files = write_reports(r, out.string(), {});
  for (const char* name : {"drift.csv", "drift_static.png", "drift_moving.png"}) {
    EXPECT_TRUE(fs::is_regular_file(out / name)) << name;
    EXPECT_TRUE(is_report_file(name)) << name;
  }
  EXPECT_EQ(sot::read_file((out / "drift.csv").string()), csv);
}

}  // namespace

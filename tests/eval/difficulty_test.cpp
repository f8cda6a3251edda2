// The difficulty figures of a tracklet set (eval/difficulty.hpp) on hand-built tracklets: the
// reports' two floor rows are scored by the engine and the motion quantiles come from the GT steps.
#include <gtest/gtest.h>

#include <cmath>

#include "eval/difficulty.hpp"

namespace {

using sot::contracts::Tracklet;
using sot::contracts::TrackletFrame;

// A tracklet of n frames 0.5 s apart; frame k at centre c0 + k * step, heading yaw0 + k * dyaw.
Tracklet tracklet(int id, const std::string& category, int n, Eigen::Vector3d step, double dyaw, Eigen::Vector3d wlh) {
  Tracklet t;
  t.instance_token = sot::make_token("instance", id);
  t.category = category;
  t.scene_name = "scene-0003";
  for (int k = 0; k < n; ++k) {
    TrackletFrame f;
    f.sample_token = sot::make_token("sample", id * 1000 + k);
    f.timestamp = 1000000 + k * 500000;
    f.gt_box = sot::Box::from_yaw(Eigen::Vector3d(50.0, 20.0 * id, 0.8) + k * step, wlh, 0.3 + k * dyaw);
    f.num_lidar_pts = 10;
    f.ego_distance = 20.0;
    t.frames.push_back(f);
  }
  return t;
}

sot::contracts::TrackletSet make_set() {
  sot::contracts::TrackletSet set;
  // Car: one parked (never moves), one driving straight at 12 m/s (6 m per step, more than its length).
  set.tracklets.push_back(tracklet(0, "Car", 10, Eigen::Vector3d::Zero(), 0.0, {1.9, 4.6, 1.7}));
  set.tracklets.push_back(tracklet(1, "Car", 10, {6.0, 0.0, 0.0}, 0.0, {1.9, 4.6, 1.7}));
  // Pedestrian: walking 1.2 m/s while turning 10 deg per step.
  set.tracklets.push_back(tracklet(2, "Pedestrian", 6, {0.6, 0.0, 0.0}, 10.0 * M_PI / 180.0, {0.7, 0.7, 1.8}));
  set.fingerprint.category_order = {"Car", "Pedestrian", "Truck"};
  set.fingerprint.per_category["Car"] = {2, 20};
  set.fingerprint.per_category["Pedestrian"] = {1, 6};
  set.fingerprint.per_category["Truck"] = {0, 0};  // no tracklets: left out
  return set;
}

TEST(Difficulty, FloorsAndMotionOfHandBuiltTracklets) {
  const auto d = sot::eval::measure_difficulty(make_set(), 1);
  ASSERT_EQ(d.categories.size(), 2u);
  const auto& car = d.categories[0];
  EXPECT_EQ(car.category, "Car");
  EXPECT_EQ(car.tracklets, 2);
  EXPECT_EQ(car.frames, 20);
  // Static: the parked car scores 1 on every frame, the driving one only on its first (overlap 0
  // and error >= 6 m after). Success curve: 20/20 frames pass t = 0, 11/20 every t > 0; trapezoid:
  // 0.05 x (1 / 2 + 19 x 0.55 + 0.55 / 2) = 0.56125. Precision: 11/20 at every threshold.
  EXPECT_NEAR(car.static_floor.success, 56.125, 1e-9);
  EXPECT_NEAR(car.static_floor.precision, 55.0, 1e-9);
  // Constant velocity from the first two boxes is exact on both straight tracklets.
  EXPECT_NEAR(car.constant_velocity_floor.success, 100.0, 1e-9);
  EXPECT_NEAR(car.constant_velocity_floor.precision, 100.0, 1e-9);
  // Steps: 9 parked (0 m/s), 9 driving (12 m/s).
  EXPECT_EQ(car.steps, 18);
  EXPECT_NEAR(car.moving_share, 0.5, 1e-12);
  EXPECT_NEAR(car.speed_q90, 12.0, 1e-9);
  EXPECT_NEAR(car.turn_rate_q90, 0.0, 1e-9);
  const auto& ped = d.categories[1];
  EXPECT_NEAR(ped.speed_q50, 1.2, 1e-9);
  EXPECT_NEAR(ped.turn_rate_q50, 20.0, 1e-6);  // 10 deg per 0.5 s
  EXPECT_NEAR(ped.moving_share, 1.0, 1e-12);
  // Turning at a steady rate: the report's constant-velocity oracle (eval/floors.hpp) turns the
  // heading at the first step's rate too, so it is exact up to rounding (an overlap of 0.99999...
  // or an error of 1e-16 m misses only the curves' end thresholds, overlap 1 and error 0).
  EXPECT_GT(ped.constant_velocity_floor.success, 98.0);
  EXPECT_GT(ped.constant_velocity_floor.precision, 98.0);
  // The same numbers on more threads; the JSON and the table carry them.
  const auto d2 = sot::eval::measure_difficulty(make_set(), 4);
  EXPECT_EQ(d2.to_json(), d.to_json());
  EXPECT_NEAR(d.to_json()["Car"]["static_floor"]["success"].get<double>(), 56.125, 1e-9);
  EXPECT_NE(d.to_text().find("| Car | 2 / 20 | 56.1 / 55.0 | 100.0 / 100.0 | 50.0% |"), std::string::npos) << d.to_text();
}

}  // namespace

// Box slack: the gaps between the extreme points inside an annotation box and
// its faces, measured on the real nuScenes keyframe (tests/data/real-frame, CC BY-NC-SA 4.0), and
// the 0.1%-scaling sensitivity. The numbers printed here are the ones in datasets/synth/README.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>

#include "datasets/synth/box_fit.hpp"
#include "src/core/point_cloud.hpp"
#include "tests/support/frame_json.hpp"

namespace {

const std::string kDir = std::string(SOTBENCH_TEST_DATA) + "/real-frame/";

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

TEST(BoxFit, HandComputedGaps) {
  const sot::Box box = sot::Box::from_yaw(Eigen::Vector3d(10, 5, 1), Eigen::Vector3d(2, 4, 2), M_PI / 2);
  // Box frame x (length) = global +y. Points at local (1.9, 0.5, 0.8), (-1.5, -0.7, -0.95), one outside.
  Eigen::Matrix3Xd pts(3, 3);
  pts.col(0) = Eigen::Vector3d(10 - 0.5, 5 + 1.9, 1.8);
  pts.col(1) = Eigen::Vector3d(10 + 0.7, 5 - 1.5, 0.05);
  pts.col(2) = Eigen::Vector3d(10, 5 + 2.1, 1.0);
  const auto fit = sot::synth::box_fit(box, pts);
  EXPECT_EQ(fit.points, 2);
  EXPECT_NEAR(fit.length_gap, 0.1, 1e-9);  // front: 2 - 1.9; back: 2 - 1.5
  EXPECT_NEAR(fit.width_gap, 0.3, 1e-9);   // left: 1 - 0.5; right: 1 - 0.7
  EXPECT_NEAR(fit.top_gap, 0.2, 1e-9);
  EXPECT_NEAR(fit.bottom_gap, 0.05, 1e-9);
  sot::synth::ScalingSensitivity s;
  s.add(box, pts);
  EXPECT_EQ(s.inside, 2);
  EXPECT_EQ(s.inside_shrunk, 2);
  EXPECT_EQ(s.inside_grown, 2);
}

// The real frame: boxes with >= 10 points. Prints the measurement; checks that real boxes have
// slack (median gap of centimetres, not 0) and that 0.1% scaling moves few points.
TEST(BoxFit, RealFrameSlack) {
  const auto f = sot::testing::read_frame_json(kDir + "frame.json");
  const sot::Transform lidar2ego = sot::from_matrix(sot::testing::json_matrix4(f["lidar"]["lidar2ego"]));
  const sot::Transform ego2global = sot::from_matrix(sot::testing::json_matrix4(f["ego2global"]));
  const sot::Transform lidar2global = sot::sensor_to_global(ego2global, lidar2ego);
  const sot::PointCloud cloud = sot::read_pcd_bin(kDir + f["lidar"]["file"].get<std::string>()).transformed(lidar2global);
  std::vector<sot::Box> boxes;
  std::vector<std::string> groups;
  for (const auto& inst : f["instances"]) {
    const auto b = inst["bbox_3d"];
    const Eigen::Vector3d c(b[0].get<double>(), b[1].get<double>(), b[2].get<double>());
    const double yaw = b[6].get<double>();
    const Eigen::Vector3d heading = lidar2global.linear() * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0);
    boxes.push_back(sot::Box::from_yaw(lidar2global * c, Eigen::Vector3d(b[4].get<double>(), b[3].get<double>(), b[5].get<double>()),
                                       std::atan2(heading.y(), heading.x())));
    const int label = inst["bbox_label"].get<int>();
    groups.push_back(label == 0 ? "car" : (label == 7 ? "pedestrian" : "other"));
  }
  sot::synth::ScalingSensitivity all;
  for (const auto& box : boxes) all.add(box, cloud.xyz);
  std::map<std::string, std::vector<double>> length_gaps, width_gaps;
  for (int min_points : {10, 20}) {
    std::map<std::string, std::vector<double>> lg, wg, tg, bg;
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const auto fit = sot::synth::box_fit(boxes[i], cloud.xyz);
      if (fit.points < min_points) continue;
      for (const std::string& g : {groups[i], std::string("all")}) {
        lg[g].push_back(fit.length_gap);
        wg[g].push_back(fit.width_gap);
        tg[g].push_back(fit.top_gap);
        bg[g].push_back(fit.bottom_gap);
      }
    }
    for (const auto& [g, v] : lg)
      std::printf("real frame, %s, %zu boxes with >= %d points: median gap length %.3f m, width %.3f m, top %.3f m, bottom %.3f m\n",
                  g.c_str(), v.size(), min_points, median(v), median(wg[g]), median(tg[g]), median(bg[g]));
    if (min_points == 10) length_gaps = lg, width_gaps = wg;
  }
  std::printf("real frame: %ld points in %zu boxes; scaled by 0.999: %.2f%% leave; by 1.001: %.2f%% enter\n", all.inside,
              boxes.size(), 100 * all.shrink_share(), 100 * all.grow_share());
  ASSERT_GE(length_gaps["all"].size(), 8u);
  EXPECT_GT(median(length_gaps["all"]), 0.005);
  EXPECT_GT(median(width_gaps["all"]), 0.005);
  EXPECT_LT(all.shrink_share() + all.grow_share(), 0.01);
  // The figures `sotbench generate` prints beside its own (datasets/synth/generator.cpp).
  EXPECT_EQ(all.inside, 1009);
  EXPECT_NEAR(all.shrink_share(), 0.0030, 0.0001);
  EXPECT_NEAR(all.grow_share(), 0.0030, 0.0001);
}

}  // namespace

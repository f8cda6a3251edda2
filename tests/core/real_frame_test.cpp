// Golden tests on the real nuScenes keyframe (tests/data/real-frame, CC BY-NC-SA 4.0, see its README).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "src/core/box.hpp"
#include "src/core/point_cloud.hpp"
#include "tests/support/frame_json.hpp"

namespace {

const std::string kDir = std::string(SOTBENCH_TEST_DATA) + "/real-frame/";

nlohmann::json frame() { return sot::testing::read_frame_json(kDir + "frame.json"); }

Eigen::Matrix4d matrix4(const nlohmann::json& j) { return sot::testing::json_matrix4(j); }

TEST(RealFrame, ScanHas34688PointsOn32Rings) {
  const auto f = frame();
  const sot::PointCloud cloud = sot::read_pcd_bin(kDir + f["lidar"]["file"].get<std::string>());
  ASSERT_EQ(cloud.size(), 34688);
  std::vector<int> per_ring(32, 0);
  for (float r : cloud.ring) {
    ASSERT_GE(r, 0.0f);
    ASSERT_LE(r, 31.0f);
    per_ring[static_cast<int>(r)]++;
  }
  for (int n : per_ring) EXPECT_EQ(n, 1084);
  for (float i : cloud.intensity) {
    ASSERT_GE(i, 0.0f);
    ASSERT_LE(i, 255.0f);
  }
}

// Points in boxes, counted in the global frame: lidar -> ego -> global, boxes upright in the
// global frame with yaw = heading of R(lidar2global) * Rz(yaw). All 69 counts equal num_lidar_pts.
TEST(RealFrame, PointsInAll69BoxesEqualNumLidarPts) {
  const auto f = frame();
  const sot::Transform lidar2ego = sot::from_matrix(matrix4(f["lidar"]["lidar2ego"]));
  const sot::Transform ego2global = sot::from_matrix(matrix4(f["ego2global"]));
  const sot::Transform lidar2global = sot::sensor_to_global(ego2global, lidar2ego);
  const sot::PointCloud cloud =
      sot::read_pcd_bin(kDir + f["lidar"]["file"].get<std::string>()).transformed(lidar2global);
  int matched = 0, total = 0;
  for (const auto& inst : f["instances"]) {
    const auto b = inst["bbox_3d"];
    const Eigen::Vector3d c_lidar(b[0].get<double>(), b[1].get<double>(), b[2].get<double>());
    const double yaw_lidar = b[6].get<double>();
    const Eigen::Vector3d heading = lidar2global.linear() * Eigen::Vector3d(std::cos(yaw_lidar), std::sin(yaw_lidar), 0);
    const sot::Box box = sot::Box::from_yaw(lidar2global * c_lidar,
                                            Eigen::Vector3d(b[4].get<double>(), b[3].get<double>(), b[5].get<double>()),
                                            std::atan2(heading.y(), heading.x()));
    const int n = sot::count_points_in_box(box, cloud.xyz);
    EXPECT_EQ(n, inst["num_lidar_pts"].get<int>()) << "box " << total;
    matched += n == inst["num_lidar_pts"].get<int>();
    ++total;
  }
  EXPECT_EQ(total, 69);
  EXPECT_EQ(matched, 69);
}

// Projection with lidar2cam and cam2img, depth > 1 m and a 1-pixel margin.
TEST(RealFrame, ProjectionCountsPerCamera) {
  const auto f = frame();
  const sot::PointCloud cloud = sot::read_pcd_bin(kDir + f["lidar"]["file"].get<std::string>());
  const std::map<std::string, int> expected{{"CAM_FRONT", 3053},     {"CAM_FRONT_RIGHT", 3076}, {"CAM_FRONT_LEFT", 3696},
                                            {"CAM_BACK", 4820},      {"CAM_BACK_LEFT", 4089},   {"CAM_BACK_RIGHT", 3369}};
  for (const auto& [name, count] : expected) {
    const auto cam = f["cameras"][name];
    const sot::Transform lidar2cam = sot::from_matrix(matrix4(cam["lidar2cam"]));
    Eigen::Matrix3d K;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) K(r, c) = cam["cam2img"][r][c].get<double>();
    const double w = cam["width"].get<double>(), h = cam["height"].get<double>();
    int n = 0;
    for (Eigen::Index i = 0; i < cloud.size(); ++i) {
      const Eigen::Vector3d p = lidar2cam * Eigen::Vector3d(cloud.xyz.col(i));
      if (p.z() <= 1.0) continue;
      const Eigen::Vector3d uv = K * p / p.z();
      n += uv.x() > 1 && uv.x() < w - 1 && uv.y() > 1 && uv.y() < h - 1;
    }
    EXPECT_EQ(n, count) << name;
  }
}

}  // namespace

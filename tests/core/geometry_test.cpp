#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "src/core/box.hpp"
#include "src/core/error.hpp"
#include "src/core/point_cloud.hpp"
#include "src/core/token.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

TEST(Token, ParsesAndPrintsRoundTrip) {
  const std::string s = "ca9a282c9e77460f8360f564131a8af5";
  const auto t = sot::Token::parse(s);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->str(), s);
  EXPECT_EQ(sot::Token::parse("CA9A282C9E77460F8360F564131A8AF5"), t);
  EXPECT_TRUE(sot::Token::parse("")->is_null());
  EXPECT_FALSE(sot::Token::parse("ca9a282c9e77460f8360f564131a8af").has_value());   // 31 digits
  EXPECT_FALSE(sot::Token::parse("ca9a282c9e77460f8360f564131a8afg").has_value());  // not hex
  EXPECT_FALSE(sot::Token::parse(std::string(32, '0')).has_value());                // reserved
  EXPECT_NE(sot::make_token("scene", 1), sot::make_token("scene", 2));
  EXPECT_EQ(sot::make_token("scene", 1), sot::make_token("scene", 1));
}

TEST(Transform, QuaternionMatrixRoundTripAndChain) {
  const std::array<double, 4> q{0.9238795325112867, 0.0, 0.0, 0.3826834323650898};  // 45 deg about z
  const sot::Transform T = sot::make_transform({1, 2, 3}, q);
  EXPECT_NEAR(sot::yaw_of(Eigen::Quaterniond(T.linear())), M_PI / 4, 1e-12);
  const auto back = sot::to_wxyz(Eigen::Quaterniond(T.linear()));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(back[i], q[i], 1e-12);
  const Eigen::Vector3d p = T * Eigen::Vector3d(1, 0, 0);
  EXPECT_NEAR(p.x(), 1 + std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(p.y(), 2 + std::sqrt(0.5), 1e-12);
  const sot::Transform chain = sot::sensor_to_global(T, T.inverse());
  EXPECT_TRUE(chain.isApprox(sot::Transform::Identity(), 1e-12));
  EXPECT_THROW(sot::quaternion_wxyz({2, 0, 0, 0}), std::invalid_argument);
  EXPECT_NEAR(sot::wrap_angle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(sot::wrap_angle(-M_PI), M_PI, 1e-12);
}

TEST(Box, DevkitPointsInBoxRuleCountsBoundaries) {
  const sot::Box box = sot::Box::from_yaw({0, 0, 0}, {2, 4, 1.5}, 0.0);  // w=2, l=4, h=1.5
  EXPECT_TRUE(box.contains({2.0, 0, 0}));   // on the front face: inside
  EXPECT_TRUE(box.contains({0, 1.0, 0.75}));
  EXPECT_FALSE(box.contains({2.0001, 0, 0}));
  EXPECT_FALSE(box.contains({0, 1.0001, 0}));
  EXPECT_TRUE(box.contains({2.2, 0, 0}, 1.1));  // scale factor
  const sot::Box rotated = sot::Box::from_yaw({10, 0, 0}, {2, 4, 1.5}, M_PI / 2);
  EXPECT_TRUE(rotated.contains({10, 1.9, 0}));
  EXPECT_FALSE(rotated.contains({11.9, 0, 0}));
  Eigen::Matrix3Xd pts(3, 3);
  pts << 10, 10, 12, 1.9, 0, 0, 0, 0, 0;
  EXPECT_EQ(sot::count_points_in_box(rotated, pts), 2);
  const auto mask = sot::points_in_box(rotated, pts);
  EXPECT_TRUE(mask[0] && mask[1] && !mask[2]);
}

TEST(Box, CornersFootprintAndTransform) {
  const sot::Box box = sot::Box::from_yaw({1, 2, 3}, {2, 4, 6}, M_PI / 2);
  const auto c = box.corners();
  EXPECT_TRUE(c[0].isApprox(Eigen::Vector3d(1 - 1, 2 + 2, 6), 1e-12));  // (+l/2,+w/2,+h/2)
  EXPECT_TRUE(c[6].isApprox(Eigen::Vector3d(1 + 1, 2 - 2, 0), 1e-12));  // (-l/2,-w/2,-h/2)
  const auto f = box.bev_footprint();
  double area = 0;
  for (int i = 0; i < 4; ++i) area += f[i].x() * f[(i + 1) % 4].y() - f[(i + 1) % 4].x() * f[i].y();
  EXPECT_NEAR(area / 2, 8.0, 1e-12);  // counter-clockwise, l * w
  const sot::Transform T = sot::make_transform(Eigen::Vector3d(5, 0, 0), sot::yaw_quaternion(M_PI / 2));
  const sot::Box moved = box.transformed(T);
  EXPECT_TRUE(moved.center.isApprox(Eigen::Vector3d(5 - 2, 1, 3), 1e-12));
  EXPECT_NEAR(moved.yaw(), M_PI, 1e-12);
  EXPECT_TRUE(box.is_valid());
  sot::Box bad = box;
  bad.wlh.x() = 0;
  EXPECT_FALSE(bad.is_valid());
  bad.wlh.x() = std::nan("");
  EXPECT_FALSE(bad.is_valid());
}

TEST(Box, StrictCropsInBoxFrameAndAxisAligned) {
  const sot::Box box = sot::Box::from_yaw({0, 0, 0}, {1, 1, 1}, M_PI / 2);
  Eigen::Matrix3Xd pts(3, 4);
  pts << 0, 4.8, 4.7, 0, 4.7, 0, 0, 0, 0, 0, 0, 1.5;
  // In the box frame (rotated 90 deg) the world y axis is box x.
  const auto idx = sot::crop_indices_in_box_frame(box, pts, {-4.8, -4.8, -1.5}, {4.8, 4.8, 1.5});
  EXPECT_EQ(idx, (std::vector<int>{0, 2}));  // 4.8 and z = 1.5 lie on the bounds: outside
  const auto aa = sot::crop_indices_axis_aligned({0, 0, 0}, {4.75, 4.75, 10}, pts);
  EXPECT_EQ(aa, (std::vector<int>{0, 2, 3}));
}

class PcdBinFile : public ::testing::Test {
 protected:
  sot::testing::ScratchDir scratch{"pcd"};
  std::string path = scratch / "x.pcd.bin";
  void write_raw(const std::vector<float>& v, std::size_t extra_bytes = 0) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(float)));
    for (std::size_t i = 0; i < extra_bytes; ++i) out.put('\0');
  }
};

TEST_F(PcdBinFile, RoundTrip) {
  sot::PointCloud c;
  c.xyz.resize(3, 2);
  c.xyz << 1, 2, 3, 4, 5, 6;
  c.intensity = {10, 20};
  c.ring = {0, 31};
  sot::write_pcd_bin(path, c);
  const auto r = sot::read_pcd_bin(path);
  ASSERT_EQ(r.size(), 2);
  EXPECT_TRUE(r.xyz.isApprox(c.xyz));
  EXPECT_EQ(r.intensity, c.intensity);
  EXPECT_EQ(r.ring, c.ring);
  EXPECT_EQ(std::filesystem::file_size(path), 40u);
}

TEST_F(PcdBinFile, TruncatedFileNamesFileAndByteCount) {
  write_raw({1, 2, 3, 4, 5}, 7);
  try {
    sot::read_pcd_bin(path);
    FAIL() << "no error";
  } catch (const sot::InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find("27 bytes is not a multiple of 20"), std::string::npos) << e.what();
  }
}

TEST_F(PcdBinFile, NaNIsAnErrorNamingThePoint) {
  write_raw({1, 2, 3, 4, 5, 1, std::nanf(""), 3, 4, 5});
  try {
    sot::read_pcd_bin(path);
    FAIL() << "no error";
  } catch (const sot::InputError& e) {
    EXPECT_EQ(e.where(), "point 1");
  }
}

TEST(PcdBin, MissingFileIsAnInputError) {
  EXPECT_THROW(sot::read_pcd_bin("/nonexistent/x.pcd.bin"), sot::InputError);
}

}  // namespace

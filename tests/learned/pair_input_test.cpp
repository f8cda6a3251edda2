// The learned models' input (no torch): search regions, crops, seeded draws, motions.
#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "src/core/error.hpp"
#include "src/trackers/learned/pair_input.hpp"

namespace sot::trackers::learned {
namespace {

TEST(SearchRegion, P2PRegionsOfProtocolSection4) {
  EXPECT_DOUBLE_EQ(p2p_search_region("Car").hi.x(), 4.8);
  EXPECT_DOUBLE_EQ(p2p_search_region("Car").lo.z(), -1.5);
  EXPECT_DOUBLE_EQ(p2p_search_region("Pedestrian").hi.y(), 1.92);
  EXPECT_DOUBLE_EQ(p2p_search_region("Bus").hi.x(), 9.6);
  EXPECT_DOUBLE_EQ(p2p_search_region("Trailer").hi.z(), 3.0);
  EXPECT_DOUBLE_EQ(p2p_search_region("Bicycle").hi.x(), 4.8);  // our choice: the Car region
}

TEST(SearchRegion, M2TrackEnlargesTheBox) {
  const SearchRegion r = m2track_search_region({2.0, 4.0, 1.5});
  EXPECT_DOUBLE_EQ(r.hi.x(), 4.0 * 1.25 / 2 + 2.0);
  EXPECT_DOUBLE_EQ(r.lo.z(), -r.hi.z());
}

TEST(Crop, StrictInequalitiesInTheBoxFrame) {
  const Box ref = Box::from_yaw({10, 0, 0}, {2, 4, 1.5}, M_PI / 2);  // x of the box = global +y
  Eigen::Matrix3Xd xyz(3, 4);
  xyz.col(0) << 10, 4.7, 0;   // box x = 4.7: inside
  xyz.col(1) << 10, 4.8, 0;   // on the boundary: out (strict)
  xyz.col(2) << 14.7, 0, 0;   // box y = -4.7: inside
  xyz.col(3) << 10, 0, 1.6;   // above 1.5: out
  const Eigen::Matrix3Xd local = crop_to_box_frame(ref, xyz, p2p_search_region("Car"));
  ASSERT_EQ(local.cols(), 2);
  EXPECT_NEAR(local(0, 0), 4.7, 1e-12);
  EXPECT_NEAR(local(1, 1), -4.7, 1e-12);
}

TEST(Sampling, WithoutRepetitionWhenEnoughPoints) {
  const std::vector<int> s = sample_indices(1000, 256, 42);
  ASSERT_EQ(s.size(), 256u);
  EXPECT_EQ(std::set<int>(s.begin(), s.end()).size(), 256u);
  EXPECT_TRUE(std::all_of(s.begin(), s.end(), [](int i) { return i >= 0 && i < 1000; }));
  EXPECT_EQ(s, sample_indices(1000, 256, 42));
  EXPECT_NE(s, sample_indices(1000, 256, 43));
}

TEST(Sampling, EveryPointOnceThenRepeatsWhenTooFew) {
  const std::vector<int> s = sample_indices(5, 12, 7);
  ASSERT_EQ(s.size(), 12u);
  EXPECT_EQ(std::set<int>(s.begin(), s.begin() + 5).size(), 5u);
  EXPECT_TRUE(sample_indices(0, 12, 7).empty());
}

TEST(Rows, PaddingForAnEmptyFrameAndTimeChannel) {
  std::vector<float> rows;
  Eigen::Matrix3Xd one(3, 1);
  one << 1, 2, 3;
  append_frame_rows(rows, Eigen::Matrix3Xd(3, 0), 4, 0.0f, 1);
  const std::vector<int> used = append_frame_rows(rows, one, 4, 1.0f, 1);
  ASSERT_EQ(rows.size(), 8u * kPointChannels);
  EXPECT_TRUE(std::all_of(rows.begin(), rows.begin() + 4 * kPointChannels, [](float v) { return v == 0.0f; }));
  EXPECT_EQ(used, std::vector<int>(4, 0));
  EXPECT_EQ(rows[4 * kPointChannels + 0], 1.0f);
  EXPECT_EQ(rows[4 * kPointChannels + 3], 1.0f);  // t
  EXPECT_EQ(rows[4 * kPointChannels + 4], 1.0f);  // valid
}

TEST(Motion, ApplyAndRecoverAreInverse) {
  const Box ref = Box::from_yaw({3, -2, 1}, {2, 4, 1.5}, 0.7);
  const Eigen::Vector4d m(1.5, -0.4, 0.1, 0.2);
  const Box moved = apply_motion(ref, m);
  EXPECT_NEAR((moved.center - ref.center).norm(), Eigen::Vector3d(1.5, -0.4, 0.1).norm(), 1e-12);
  EXPECT_NEAR(moved.yaw(), 0.9, 1e-12);
  EXPECT_TRUE(motion_between(ref, moved).isApprox(m, 1e-12));
}

TEST(ModelKind, NamesAndBadName) {
  EXPECT_EQ(parse_model_kind("m2track-lite", "f", "model"), ModelKind::m2track_lite);
  EXPECT_EQ(model_name(ModelKind::p2p_lite), "p2p-lite");
  EXPECT_THROW(parse_model_kind("p3p", "f", "model"), InputError);
}

}  // namespace
}  // namespace sot::trackers::learned

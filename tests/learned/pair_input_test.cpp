// The learned models' input (no torch): search regions, crops, seeded draws, motions.
#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "datasets/nuscenes/protocol_data.hpp"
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

TEST(SearchRegion, M2TrackEnlargesTheBoxPerAxis) {
  const SearchRegion r = m2track_search_region({2.0, 4.0, 1.5});
  EXPECT_DOUBLE_EQ(r.hi.x(), 4.0 * 1.25 / 2 + 2.0);  // x: the length
  EXPECT_DOUBLE_EQ(r.hi.y(), 2.0 * 1.25 / 2 + 2.0);  // y: the width
  EXPECT_DOUBLE_EQ(r.hi.z(), 1.5 * 1.25 / 2 + 2.0);
  EXPECT_DOUBLE_EQ(r.lo.z(), -r.hi.z());
}

TEST(SearchRegion, BothModelsCropAboveTheGround) {
  const Eigen::Vector3d wlh(2.0, 4.0, 1.5);
  EXPECT_DOUBLE_EQ(search_region(ModelKind::p2p_lite, "Car", wlh).lo.z(), -0.75 + kGroundClearance);
  EXPECT_DOUBLE_EQ(search_region(ModelKind::m2track_lite, "Car", wlh).lo.z(), -0.75 + kGroundClearance);
  EXPECT_DOUBLE_EQ(search_region(ModelKind::p2p_lite, "Car", wlh).hi.z(), 1.5);
}

TEST(Context, SizeThenCategoryOneHot) {
  const std::vector<float> c = pair_context("Bus", {2.5, 11.0, 3.5});
  ASSERT_EQ(c.size(), static_cast<std::size_t>(kContextChannels));
  EXPECT_EQ(c[1], 11.0f);
  for (int i = 0; i < kCategories; ++i) EXPECT_EQ(c[static_cast<std::size_t>(3 + i)], i == 4 ? 1.0f : 0.0f) << i;
  const std::vector<float> u = pair_context("Tram", {1, 1, 1});
  EXPECT_TRUE(std::all_of(u.begin() + 3, u.end(), [](float v) { return v == 0.0f; }));
  EXPECT_EQ(category_index("Motorcycle"), 6);
  EXPECT_EQ(category_index("car"), -1);
}

// The one-hot's order is part of the shipped weights' input, so it is fixed in the trackers (which
// do not use the dataset reader); it must be the taxonomy's order of the tracking categories.
TEST(Context, TheOneHotFollowsTheTaxonomysCategoryOrder) {
  const auto& categories = sot::nuscenes::taxonomy().tracking_categories;
  ASSERT_EQ(categories.size(), static_cast<std::size_t>(kCategories));
  for (std::size_t i = 0; i < categories.size(); ++i) EXPECT_EQ(category_index(categories[i]), static_cast<int>(i)) << categories[i];
}

TEST(Crop, StrictInequalitiesInTheBoxFrame) {
  const Box ref = Box::from_yaw({10, 0, 0}, {2, 4, 1.5}, M_PI / 2);  // x of the box = global +y
  Eigen::Matrix3Xd xyz(3, 4);
  xyz.col(0) << 10, 4.7, 0;   // box x = 4.7: inside
  xyz.col(1) << 10, 4.8, 0;   // on the boundary: out (strict)
  xyz.col(2) << 14.7, 0, 0;   // box y = -4.7: inside
  xyz.col(3) << 10, 0, 1.6;   // above 1.5: out
  const std::vector<contracts::PointSource> source{contracts::PointSource::raw, contracts::PointSource::raw,
                                                   contracts::PointSource::cue, contracts::PointSource::raw};
  const LocalCloud local = crop_to_box_frame(ref, xyz, source, p2p_search_region("Car"));
  ASSERT_EQ(local.size(), 2);
  EXPECT_NEAR(local.xyz(0, 0), 4.7, 1e-12);
  EXPECT_NEAR(local.xyz(1, 1), -4.7, 1e-12);
  EXPECT_EQ(local.cue, (std::vector<std::uint8_t>{0, 1}));
  EXPECT_EQ(crop_to_box_frame(ref, xyz, {}, p2p_search_region("Car")).cue, (std::vector<std::uint8_t>{0, 0}));  // no sources: raw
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

TEST(Rows, PaddingForAnEmptyFrameTimeMaskAndCueChannels) {
  const Eigen::Vector3d wlh(2, 4, 1.5);
  std::vector<float> rows;
  LocalCloud one;
  one.xyz.resize(3, 1);
  one.xyz << 1, 2, 3;
  one.cue = {1};
  append_frame_rows(rows, LocalCloud{Eigen::Matrix3Xd(3, 0), {}}, 4, true, wlh, 1);
  const std::vector<int> used = append_frame_rows(rows, one, 4, false, wlh, 1);
  ASSERT_EQ(rows.size(), 8u * kPointChannels);
  EXPECT_TRUE(std::all_of(rows.begin(), rows.begin() + 4 * kPointChannels, [](float v) { return v == 0.0f; }));
  EXPECT_EQ(used, std::vector<int>(4, 0));
  const float* r = &rows[4 * kPointChannels];
  EXPECT_EQ(r[0], 1.0f);
  EXPECT_EQ(r[3], 1.0f);  // t: current
  EXPECT_EQ(r[4], 1.0f);  // valid
  EXPECT_EQ(r[5], 0.5f);  // mask: unknown in the current frame
  EXPECT_EQ(r[6], 1.0f);  // cue
  // The previous frame's mask: 1 inside the box (x along the length 4, y along the width 2).
  LocalCloud two;
  two.xyz.resize(3, 2);
  two.xyz.col(0) << 1.9, 0.9, 0.7;   // inside
  two.xyz.col(1) << 0.0, 1.1, 0.0;   // beyond the half width
  two.cue = {0, 0};
  std::vector<float> prev;
  const std::vector<int> u = append_frame_rows(prev, two, 2, true, wlh, 3);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(prev[static_cast<std::size_t>(k * kPointChannels + 3)], 0.0f);
    EXPECT_EQ(prev[static_cast<std::size_t>(k * kPointChannels + 5)], u[static_cast<std::size_t>(k)] == 0 ? 1.0f : 0.0f);
  }
}

TEST(Compose, RecentreAlwaysMotionAndYawOnlyWhenMoving) {
  ModelOutput o;
  o.recentre = {-0.3, 0.1};
  o.motion = {1.0, 0.0, 0.2};
  o.moving = false;
  EXPECT_TRUE(compose_motion(o).isApprox(Eigen::Vector4d(-0.3, 0.1, 0, 0)));
  o.moving = true;
  EXPECT_TRUE(compose_motion(o).isApprox(Eigen::Vector4d(0.7, 0.1, 0, 0.2)));
  o.refine = {1.0, 0.0};  // in the stage-1 box frame, turned by 0.2 rad
  EXPECT_TRUE(compose_motion(o).isApprox(Eigen::Vector4d(0.7 + std::cos(0.2), 0.1 + std::sin(0.2), 0, 0.2)));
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

// The virtual-cue generator (src/cues) on hand-made frames: the pixel-space nearest neighbour
// against brute force, a planar wall, the strategies'
// counts, padding, ownership by the first mask, masks without points, seeding and the config.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>

#include <opencv2/imgproc.hpp>

#include "src/core/error.hpp"
#include "src/cues/config.hpp"
#include "src/cues/generator.hpp"
#include "src/cues/mask_runs.hpp"
#include "src/cues/pixel_index.hpp"
#include "src/cues/projection.hpp"
#include "tests/support/camera_test_frame.hpp"

namespace {

using namespace sot::cues;

TEST(PixelIndex, MatchesBruteForceWithTies) {
  std::mt19937 gen(7);
  for (int trial = 0; trial < 40; ++trial) {
    // Few distinct coordinates so that equal distances are common; queries also outside the points.
    const int n = 1 + trial * 13;
    const int spread = 5 + trial * 7;
    std::uniform_int_distribution<int> coord(0, spread);
    std::vector<PixelPoint> pts(static_cast<std::size_t>(n));
    for (auto& p : pts) p = {coord(gen) + 100, coord(gen) + 50};
    const PixelIndex index(pts);
    std::uniform_int_distribution<int> query(-spread, 2 * spread);
    std::vector<int> got;
    for (int q = 0; q < 50; ++q) {
      const int qx = query(gen) + 100, qy = query(gen) + 50;
      for (const int k : {1, 5, 17}) {
        index.nearest(qx, qy, k, got);
        ASSERT_EQ(got, brute_force_nearest(pts, qx, qy, k)) << "trial " << trial << " query " << qx << "," << qy << " k " << k;
      }
    }
  }
}

// A wall perpendicular to the camera axis at camera depth `depth`, sampled on a grid of lidar points.
void add_wall(sot::contracts::Frame& f, double depth) {
  const sot::contracts::CameraModel cam = sot::contracts::CameraModel::of(f, f.cameras[0]);
  std::vector<Eigen::Vector3d> pts;
  for (int u = 600; u < 1000; u += 9)
    for (int v = 300; v < 700; v += 23) pts.push_back(cam.lift(u + 0.3, v + 0.6, depth));
  sot::PointCloud raw;
  raw.xyz.resize(3, static_cast<Eigen::Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) raw.xyz.col(static_cast<Eigen::Index>(i)) = pts[i];
  sot::contracts::set_raw_points(f, raw);
}

sot::masks::MaskInstance rect_mask(int x0, int y0, int x1, int y1, const std::string& label = "car", float score = 0.9f) {
  cv::Mat1b m(900, 1600, std::uint8_t{0});
  m(cv::Rect(x0, y0, x1 - x0, y1 - y0)) = 1;
  sot::masks::MaskInstance inst;
  inst.label = label;
  inst.score = score;
  inst.rle = sot::masks::encode(m);
  inst.box_xyxy = sot::masks::box_of(inst.rle);
  return inst;
}

sot::masks::MaskFile one_file(std::vector<sot::masks::MaskInstance> inst) {
  sot::masks::MaskFile file;
  file.width = 1600;
  file.height = 900;
  file.instances = std::move(inst);
  return file;
}

TEST(Generator, PlanarWallGivesCuesOnTheWall) {
  auto f = sot::testing::camera_test_frame();
  add_wall(f, 20.0);
  const sot::contracts::CameraModel cam = sot::contracts::CameraModel::of(f, f.cameras[0]);
  for (const std::string& assoc : association_names()) {
    CueConfig c;
    c.association = assoc;
    const CueSet set = generate_cues(f, {one_file({rect_mask(650, 350, 900, 600)})}, c);
    ASSERT_EQ(set.cues.size(), 120u) << assoc;
    ASSERT_EQ(set.masks.size(), 1u);
    EXPECT_GT(set.masks[0].lidar_points, 100);
    for (const Cue& q : set.cues) {
      const Eigen::Vector3d p = cam.project(q.lidar_xyz);
      EXPECT_NEAR(p.z(), 20.0, 1e-6) << assoc;
      EXPECT_NEAR(p.x(), q.px + 0.5, 1e-3);
      EXPECT_NEAR(p.y(), q.py + 0.5, 1e-3);
      EXPECT_GE(q.px, 650);
      EXPECT_LT(q.px, 900);
      EXPECT_TRUE((f.lidar2global() * q.lidar_xyz).isApprox(q.global_xyz, 1e-12));
    }
  }
}

TEST(Generator, StrategiesGiveTheCountsTheyPromise) {
  CueConfig c;  // near 10 m, far 50 m, lambda 120
  for (const double range : {5.0, 10.0, 20.0, 30.0, 50.0, 80.0}) {
    const double t = std::clamp((range - 10.0) / 40.0, 0.0, 1.0);
    c.strategy = 1;
    EXPECT_EQ(cue_count(c, range), std::lround(120 * (2 - t))) << range;
    c.strategy = 2;
    EXPECT_EQ(cue_count(c, range), std::lround(120 * (1 + t))) << range;
    c.strategy = 3;
    EXPECT_EQ(cue_count(c, range), 120) << range;
  }
  // Through the generator: a wall at 20 m is a quarter of the way from near to far.
  auto f = sot::testing::camera_test_frame();
  add_wall(f, 20.0);
  const std::map<int, std::size_t> expected{{1, 210}, {2, 150}, {3, 120}};
  for (const auto& [strategy, count] : expected) {
    c.strategy = strategy;
    EXPECT_EQ(generate_cues(f, {one_file({rect_mask(650, 350, 900, 600)})}, c).cues.size(), count) << strategy;
  }
}

TEST(Generator, SmallMaskIsPaddedWithItsFirstDrawnPixel) {
  auto f = sot::testing::camera_test_frame();
  add_wall(f, 20.0);
  // Three pixels, one of them holding the wall point at pixel (708, 415).
  const CueSet set = generate_cues(f, {one_file({rect_mask(707, 415, 710, 416)})}, CueConfig{});
  ASSERT_EQ(set.cues.size(), 120u);
  std::set<std::pair<int, int>> distinct;
  for (const Cue& q : set.cues) distinct.insert({q.px, q.py});
  EXPECT_EQ(distinct.size(), 3u);
  for (std::size_t i = 3; i < set.cues.size(); ++i) {
    EXPECT_EQ(set.cues[i].px, set.cues[0].px);
    EXPECT_EQ(set.cues[i].py, set.cues[0].py);
  }
}

TEST(Generator, LargeMaskDrawsDistinctPixels) {
  auto f = sot::testing::camera_test_frame();
  add_wall(f, 20.0);
  CueConfig c;
  c.lambda = 500;
  const CueSet set = generate_cues(f, {one_file({rect_mask(650, 350, 680, 380)})}, c);  // 900 pixels
  std::set<std::pair<int, int>> distinct;
  for (const Cue& q : set.cues) distinct.insert({q.px, q.py});
  EXPECT_EQ(distinct.size(), 500u);
}

TEST(Generator, FirstMaskOwnsOverlapAndEmptyMasksGiveNoCues) {
  auto f = sot::testing::camera_test_frame();
  add_wall(f, 20.0);
  // Mask 1 lies inside mask 0: it owns no point. Mask 2 is off the wall: no point either.
  const CueSet set = generate_cues(
      f, {one_file({rect_mask(600, 300, 1000, 700), rect_mask(700, 400, 800, 500), rect_mask(1200, 100, 1300, 200)})}, CueConfig{});
  ASSERT_EQ(set.masks.size(), 3u);
  EXPECT_GT(set.masks[0].lidar_points, 0);
  EXPECT_EQ(set.masks[1].lidar_points, 0);
  EXPECT_EQ(set.masks[2].lidar_points, 0);
  EXPECT_EQ(set.masks_with_lidar(), 1u);
  EXPECT_EQ(set.cues.size(), 120u);
  for (const Cue& q : set.cues) EXPECT_EQ(q.mask, 0);
}

TEST(Generator, ScoreAndClassFilters) {
  auto f = sot::testing::camera_test_frame();
  add_wall(f, 20.0);
  const auto file = one_file({rect_mask(600, 300, 800, 700, "car", 0.3f), rect_mask(800, 300, 1000, 700, "pedestrian", 0.8f)});
  CueConfig c;
  c.score_threshold = 0.5;
  auto set = generate_cues(f, {file}, c);
  ASSERT_EQ(set.masks.size(), 1u);
  EXPECT_EQ(set.masks[0].label, "pedestrian");
  c.score_threshold = 0;
  c.classes = {"car"};
  set = generate_cues(f, {file}, c);
  ASSERT_EQ(set.masks.size(), 1u);
  EXPECT_EQ(set.masks[0].mask, 0);
}

TEST(Generator, DrawsDependOnSeedAndTokenOnly) {
  auto f = sot::testing::camera_test_frame();
  add_wall(f, 20.0);
  const auto files = std::vector<sot::masks::MaskFile>{one_file({rect_mask(600, 300, 1000, 700)})};
  const auto pixels = [&](const sot::contracts::Frame& frame, std::uint64_t seed) {
    CueConfig c;
    c.seed = seed;
    std::vector<std::pair<int, int>> out;
    for (const Cue& q : generate_cues(frame, files, c).cues) out.emplace_back(q.px, q.py);
    return out;
  };
  EXPECT_EQ(pixels(f, 1), pixels(f, 1));
  EXPECT_NE(pixels(f, 1), pixels(f, 2));
  auto g = f;
  g.lidar_token = sot::make_token("cue-test-lidar", 2);
  EXPECT_NE(pixels(f, 1), pixels(g, 1));
}

TEST(Generator, MasksAtHalfResolutionUseScaledIntrinsics) {
  auto f = sot::testing::camera_test_frame();
  add_wall(f, 20.0);
  const auto full = one_file({rect_mask(650, 350, 900, 600)});
  const auto half = masks::resize_masks(full, 800, 450);
  EXPECT_EQ(half.width, 800);
  const CueSet set = generate_cues(f, {half}, CueConfig{});
  ASSERT_EQ(set.cues.size(), 120u);
  const sot::contracts::CameraModel cam = sot::contracts::CameraModel::of(f, f.cameras[0], 800, 450);
  for (const Cue& q : set.cues) {
    EXPECT_GE(q.px, 325);
    EXPECT_LT(q.px, 450);
    EXPECT_NEAR(cam.project(q.lidar_xyz).z(), 20.0, 1e-6);
  }
}

TEST(MaskRuns, MembershipAndPixelsMatchTheDecodedMask) {
  cv::Mat1b m(37, 23, std::uint8_t{0});
  cv::circle(m, cv::Point(11, 18), 9, cv::Scalar(1), -1);
  m(cv::Rect(0, 0, 23, 3)) = 1;  // runs crossing column boundaries
  const MaskRuns runs(sot::masks::encode(m));
  std::int64_t k = 0;
  for (int x = 0; x < m.cols; ++x)
    for (int y = 0; y < m.rows; ++y) {
      EXPECT_EQ(runs.contains(x, y), m(y, x) != 0) << x << "," << y;
      if (m(y, x)) {
        int px = -1, py = -1;
        runs.pixel(k++, px, py);
        EXPECT_EQ(px, x);
        EXPECT_EQ(py, y);
      }
    }
  EXPECT_EQ(k, runs.area());
  EXPECT_EQ(runs.y0(), 0);
  EXPECT_EQ(runs.x0(), 0);
  EXPECT_EQ(runs.x1(), 22);
}

TEST(CueConfig, ReadsRejectsUnknownKeysAndRoundTrips) {
  const CueConfig c = read_cue_config(nlohmann::json{{"lambda", 50}, {"strategy", 1}, {"association", "median"}}, "cues.json");
  EXPECT_EQ(c.lambda, 50);
  EXPECT_EQ(c.strategy, 1);
  EXPECT_EQ(c.association, "median");
  EXPECT_EQ(to_json(read_cue_config(to_json(c), "x")), to_json(c));
  EXPECT_THROW(read_cue_config(nlohmann::json{{"lamda", 50}}, "cues.json"), sot::InputError);
  EXPECT_THROW(read_cue_config(nlohmann::json{{"strategy", 4}}, "cues.json"), sot::InputError);
  EXPECT_THROW(read_cue_config(nlohmann::json{{"association", "closest"}}, "cues.json"), sot::InputError);
  EXPECT_THROW(read_cue_config(nlohmann::json{{"near_m", 60}}, "cues.json"), sot::InputError);
  try {
    read_cue_config(nlohmann::json{{"lamda", 50}}, "cues.json");
  } catch (const sot::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lambda"), std::string::npos) << e.what();
  }
}

}  // namespace

// The cue generator on the real nuScenes keyframe (tests/data/real-frame) with oracle masks from
// its 69 boxes, and on the generated tiny dataset with its segmentor's masks: the projection
// counts of the real frame's README come from the cue projector, oracle cues lower the share of
// boxes with < 50 points, and the cues are identical on 1 and 2 threads and in reverse order.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "datasets/nuscenes/frames.hpp"
#include "datasets/nuscenes/tables_io.hpp"
#include "src/app/cue_keyframes.hpp"
#include "src/cues/generator.hpp"
#include "src/cues/projection.hpp"
#include "src/masks/mask_file.hpp"
#include "tests/support/real_frame_dataset.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

using namespace sot;

class RealFrameCues : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new sot::testing::ScratchDir("real-frame-cues");
    const nuscenes::Tables t = sot::testing::real_frame_tables();
    nuscenes::write_tables(t, scratch_->str(), "v1.0-real-frame");
    sot::testing::copy_real_frame_files(scratch_->str(), t);
    dataset_ = new nuscenes::Dataset(nuscenes::Dataset::open(scratch_->str(), "v1.0-real-frame"));
  }
  static void TearDownTestSuite() {
    delete dataset_;
    delete scratch_;
  }
  static inline sot::testing::ScratchDir* scratch_ = nullptr;
  static inline nuscenes::Dataset* dataset_ = nullptr;
};

TEST_F(RealFrameCues, ProjectionCountsOfTheReadmeComeFromTheCueProjector) {
  const auto keyframes = app::cue_keyframes(*dataset_, {"scene-0061"});
  ASSERT_EQ(keyframes.size(), 1u);
  const contracts::Frame f = nuscenes::make_frame(*dataset_, keyframes[0].frame);
  ASSERT_EQ(f.sensor_points.size(), 34688);
  // The README's rule: depth > 1 m and a 1-pixel margin.
  const std::map<std::string, std::size_t> expected{{"CAM_FRONT", 3053}, {"CAM_FRONT_RIGHT", 3076}, {"CAM_FRONT_LEFT", 3696},
                                                    {"CAM_BACK", 4820},  {"CAM_BACK_LEFT", 4089},   {"CAM_BACK_RIGHT", 3369}};
  ASSERT_EQ(f.cameras.size(), 6u);
  for (const auto& cam : f.cameras) {
    const auto pts = cues::project_points(f.sensor_points.xyz, cues::CameraModel::of(f, cam), {1.0, 1});
    EXPECT_EQ(pts.size(), expected.at(cam.channel)) << cam.channel;
  }
}

TEST_F(RealFrameCues, OracleCuesLowerTheShareOfSparseBoxes) {
  const auto keyframes = app::cue_keyframes(*dataset_, {"scene-0061"});
  ASSERT_EQ(keyframes.size(), 1u);
  const auto& k = keyframes[0];
  ASSERT_EQ(k.boxes.size(), 69u);
  contracts::Frame f = nuscenes::make_frame(*dataset_, k.frame);
  const auto masks = cues::oracle_masks(f, app::oracle_boxes(k));
  ASSERT_EQ(masks.size(), 6u);
  std::size_t num_masks = 0;
  for (const auto& m : masks) {
    EXPECT_EQ(m.width, 1600);
    num_masks += m.instances.size();
  }
  EXPECT_GT(num_masks, 30u);
  const cues::CueSet set = cues::generate_cues(f, masks, cues::CueConfig{});
  EXPECT_EQ(set.cues.size(), 120 * set.masks_with_lidar());
  const Eigen::Matrix3Xd raw = f.points.xyz;
  cues::append_cues(f, set);
  EXPECT_EQ(f.num_cues(), set.cues.size());
  int sparse_raw = 0, sparse_with_cues = 0;
  for (const auto& b : k.boxes) {
    const int n_raw = count_points_in_box(b.box, raw);
    EXPECT_EQ(n_raw, b.num_lidar_pts) << b.token.str();
    sparse_raw += n_raw < 50;
    sparse_with_cues += count_points_in_box(b.box, f.points.xyz) < 50;
  }
  std::cout << "real frame, oracle masks: " << set.masks.size() << " masks, " << set.masks_with_lidar() << " with LiDAR, "
            << set.cues.size() << " cues; boxes < 50 points: raw " << sparse_raw << " / 69, with cues " << sparse_with_cues
            << " / 69\n";
  EXPECT_LT(sparse_with_cues, sparse_raw);
}

// Every keyframe of the generated tiny dataset (its segmentor's mask files).
TEST(TinyDatasetCues, IdenticalOnOneAndTwoThreadsAndInReverseOrder) {
  const nuscenes::Dataset d = nuscenes::Dataset::open(SOTBENCH_TINY_ROOT, "v1.0-synth-tiny");
  std::vector<std::string> scenes;
  for (const auto& s : d.tables().scene) scenes.push_back(s.name);
  const auto keyframes = app::cue_keyframes(d, scenes);
  ASSERT_GE(keyframes.size(), 20u);
  std::vector<contracts::Frame> frames;
  std::vector<std::vector<masks::MaskFile>> files;
  for (const auto& k : keyframes) {
    frames.push_back(nuscenes::make_frame(d, k.frame));
    std::vector<masks::MaskFile> per_camera;
    for (const auto& cam : frames.back().cameras) per_camera.push_back(masks::read_mask_file(cam.mask_path));
    files.push_back(std::move(per_camera));
  }
  cues::CueConfig config;
  config.seed = 11;
  const auto run = [&](int threads, bool reverse) {
    std::vector<std::vector<Eigen::Vector3d>> out(frames.size());
    tbb::task_arena arena(threads);
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, frames.size(), [&](std::size_t j) {
        const std::size_t i = reverse ? frames.size() - 1 - j : j;
        for (const auto& c : cues::generate_cues(frames[i], files[i], config).cues) out[i].push_back(c.global_xyz);
      }, tbb::simple_partitioner());
    });
    return out;
  };
  const auto one = run(1, false);
  std::size_t total = 0;
  for (const auto& v : one) total += v.size();
  EXPECT_GT(total, 1000u);
  EXPECT_EQ(one, run(2, false));
  EXPECT_EQ(one, run(2, true));
  EXPECT_EQ(one, run(1, true));
}

}  // namespace

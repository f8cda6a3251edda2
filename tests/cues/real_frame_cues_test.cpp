// The cue generator on the real nuScenes keyframe (tests/data/real-frame) with oracle masks from
// its 69 boxes, and on the generated tiny dataset with its segmentor's masks: the projection
// counts of the real frame's README come from the cue projector, oracle cues lower the share of
// boxes with < 50 points, and the cues are identical on 1 and 2 threads and in reverse order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "datasets/nuscenes/tables_io.hpp"
#include "datasets/nuscenes/protocol_data.hpp"
#include "src/cues/generator.hpp"
#include "src/cues/keyframe_cues.hpp"
#include "src/cues/mvp_export.hpp"
#include "src/cues/projection.hpp"
#include "src/masks/mask_file.hpp"
#include "tests/support/real_frame_dataset.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/tiny_keyframes.hpp"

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
  const auto keyframes = dataset_->keyframes({"scene-0061"});
  ASSERT_EQ(keyframes.size(), 1u);
  const contracts::Frame f = dataset_->frame(keyframes[0].keyframe, true);
  ASSERT_EQ(f.sensor_points.size(), 34688);
  // The README's rule: depth > 1 m and a 1-pixel margin.
  const std::map<std::string, std::size_t> expected{{"CAM_FRONT", 3053}, {"CAM_FRONT_RIGHT", 3076}, {"CAM_FRONT_LEFT", 3696},
                                                    {"CAM_BACK", 4820},  {"CAM_BACK_LEFT", 4089},   {"CAM_BACK_RIGHT", 3369}};
  ASSERT_EQ(f.cameras.size(), 6u);
  for (const auto& cam : f.cameras) {
    const auto pts = cues::project_points(f.sensor_points.xyz, sot::contracts::CameraModel::of(f, cam), {1.0, 1});
    EXPECT_EQ(pts.size(), expected.at(cam.channel)) << cam.channel;
  }
}

TEST_F(RealFrameCues, OracleCuesLowerTheShareOfSparseBoxes) {
  const auto keyframes = dataset_->keyframes({"scene-0061"});
  ASSERT_EQ(keyframes.size(), 1u);
  const auto& k = keyframes[0];
  ASSERT_EQ(k.boxes.size(), 69u);
  contracts::Frame f = dataset_->frame(k.keyframe, true);
  const auto masks = masks::oracle_masks(f, cues::oracle_boxes(*dataset_, k.boxes));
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

// --export mvp: numpy's own loader reads the file back with the right shapes, types and values.
TEST_F(RealFrameCues, MvpExportLoadsWithNumpy) {
  if (sot::testing::run_command("/usr/bin/python3 -c 'import numpy'").exit_code != 0)
    GTEST_SKIP() << "python3-numpy is not installed (scripts/setup.sh installs it)";
  const auto keyframes = dataset_->keyframes({"scene-0061"});
  const contracts::Frame f = dataset_->frame(keyframes.at(0).keyframe, true);
  const auto set = cues::generate_cues(f, masks::oracle_masks(f, cues::oracle_boxes(*dataset_, keyframes[0].boxes)), cues::CueConfig{});
  const auto& classes = nuscenes::taxonomy().segmentor_classes;
  ASSERT_EQ(classes.size(), 10u);
  cues::write_mvp_file(scratch_->str(), f, set, classes);
  const std::string npy = cues::mvp_path(scratch_->str(), f);
  EXPECT_NE(npy.find("/samples/LIDAR_TOP_VIRTUAL/n015-2018-07-24-11-22-45+0800__LIDAR_TOP__1532402927647951.pcd.bin.pkl.npy"),
            std::string::npos) << npy;
  // The expected arrays as text: virtual (x y z class score), real (x y z intensity class score index).
  const std::string vtxt = scratch_->str() + "/virtual.txt", rtxt = scratch_->str() + "/real.txt";
  {
    std::ofstream v(vtxt), r(rtxt);
    v.precision(9);
    r.precision(9);
    const auto class_of = [&](int camera, int mask, float& score) {
      for (const auto& m : set.masks)
        if (m.camera == camera && m.mask == mask) {
          score = m.score;
          const auto it = std::find(classes.begin(), classes.end(), m.label);
          return it == classes.end() ? -1 : static_cast<int>(it - classes.begin());  // -1: all-zero one-hot
        }
      return -1;
    };
    for (const auto& c : set.cues) {
      float score = 0;
      const int k = class_of(c.camera, c.mask, score);
      v << c.lidar_xyz.x() << " " << c.lidar_xyz.y() << " " << c.lidar_xyz.z() << " " << k << " " << score << "\n";
    }
    for (const auto& p : set.foreground) {
      float score = 0;
      const int k = class_of(p.camera, p.mask, score);
      r << f.sensor_points.xyz(0, p.scan_index) << " " << f.sensor_points.xyz(1, p.scan_index) << " "
        << f.sensor_points.xyz(2, p.scan_index) << " " << f.sensor_points.intensity[static_cast<std::size_t>(p.scan_index)] << " "
        << k << " " << score << " " << p.scan_index << "\n";
    }
  }
  ASSERT_GT(set.cues.size(), 1000u);
  ASSERT_GT(set.foreground.size(), 100u);
  const std::string script =
      "import numpy as np, sys\n"
      "d = np.load(sys.argv[1], allow_pickle=True).item()\n"
      "v, r = np.loadtxt(sys.argv[2], ndmin=2), np.loadtxt(sys.argv[3], ndmin=2)\n"
      "V, R, I = d['virtual_points'], d['real_points'], d['real_points_indice']\n"
      "assert sorted(d) == ['real_points', 'real_points_indice', 'virtual_points'], sorted(d)\n"
      "assert V.dtype == np.float32 and V.shape == (len(v), 14), (V.dtype, V.shape)\n"
      "assert R.dtype == np.float32 and R.shape == (len(r), 15), (R.dtype, R.shape)\n"
      "assert I.dtype == np.int64 and I.shape == (len(r),), (I.dtype, I.shape)\n"
      "assert np.allclose(V[:, :3], v[:, :3], atol=1e-4) and np.allclose(V[:, 13], v[:, 4])\n"
      "assert (V[:, 3:13].sum(1) == (v[:, 3] >= 0)).all() and (V[v[:, 3] >= 0, 3:13].argmax(1) == v[v[:, 3] >= 0, 3]).all()\n"
      "assert np.allclose(R[:, :4], r[:, :4], atol=1e-4) and (I == r[:, 6]).all() and np.allclose(R[:, 14], r[:, 5])\n"
      "assert (R[:, 4:14].sum(1) == (r[:, 4] >= 0)).all() and (R[r[:, 4] >= 0, 4:14].argmax(1) == r[r[:, 4] >= 0, 4]).all()\n"
      "print('numpy read', V.shape, R.shape)\n";
  const std::string py = scratch_->str() + "/check.py";
  std::ofstream(py) << script;
  const auto run = sot::testing::run_command("/usr/bin/python3 " + py + " '" + npy + "' " + vtxt + " " + rtxt);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("numpy read"), std::string::npos) << run.output;
}

// Every keyframe of the generated tiny dataset (its segmentor's mask files).
TEST(TinyDatasetCues, IdenticalOnOneAndTwoThreadsAndInReverseOrder) {
  const std::vector<contracts::Frame>& frames = sot::testing::tiny_keyframes().frames;
  const std::vector<std::vector<masks::MaskFile>>& files = sot::testing::tiny_keyframes().mask_files;
  ASSERT_GE(frames.size(), 20u);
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

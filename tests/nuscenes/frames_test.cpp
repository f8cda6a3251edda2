// The Frame contract from nuScenes tracklets (datasets/nuscenes/frames.hpp) on the real keyframe:
// the same points as the engine's cloud path, the raw scan in the sensor frame, six cameras with
// their own ego poses and paths, provenance flags, and the first box given separately.
#include <gtest/gtest.h>

#include <filesystem>

#include "datasets/nuscenes/frames.hpp"
#include "datasets/nuscenes/keyframes.hpp"
#include "datasets/nuscenes/tables_io.hpp"
#include "datasets/nuscenes/tracklets.hpp"
#include "src/core/error.hpp"
#include "tests/support/real_frame_dataset.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

using namespace sot::nuscenes;

class RealFrameFrames : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new sot::testing::ScratchDir("real-frame-frames");
    const Tables t = sot::testing::real_frame_tables();
    write_tables(t, scratch_->str(), "v1.0-real-frame");
    sot::testing::copy_real_frame_files(scratch_->str(), t);
    dataset_ = new Dataset(Dataset::open(scratch_->str(), "v1.0-real-frame"));
    set_ = new TrackletSet(build_tracklets(*dataset_, {"all", {}}));
  }
  static void TearDownTestSuite() {
    delete set_;
    delete dataset_;
    delete scratch_;
  }
  static inline sot::testing::ScratchDir* scratch_ = nullptr;
  static inline Dataset* dataset_ = nullptr;
  static inline TrackletSet* set_ = nullptr;
};

TEST_F(RealFrameFrames, PointsAreTheEnginesCloudAndTheRawScan) {
  const TrackletFrame& tf = set_->tracklets.front().frames.front();
  const sot::contracts::Frame f = dataset_->frame(tf.keyframe, true);
  const sot::PointCloud engine = load_frame_cloud(*dataset_, tf);
  ASSERT_EQ(f.num_points(), 34688u);
  EXPECT_TRUE(f.points.xyz == engine.xyz);  // bit for bit: the same transform of the same file
  EXPECT_EQ(f.points.intensity, engine.intensity);
  const sot::PointCloud raw = sot::read_pcd_bin(f.lidar_path);
  EXPECT_TRUE(f.sensor_points.xyz == raw.xyz);
  EXPECT_EQ(f.source.size(), f.num_points());
  EXPECT_EQ(f.num_cues(), 0u);
  EXPECT_EQ(f.sample_token, tf.sample_token);
  EXPECT_EQ(f.lidar_token, dataset_->tables().sample_data[static_cast<std::size_t>(sample_keyframe(*dataset_, static_cast<Index>(tf.keyframe)).lidar)].token);
  EXPECT_EQ(f.timestamp, 1532402927647951);
  // lidar2global() maps the raw scan onto the global points.
  EXPECT_LT((f.lidar2global() * f.sensor_points.xyz.col(100) - f.points.xyz.col(100)).norm(), 1e-9);
  // Every tracklet of the sample sees the same frame (one keyframe).
  const sot::contracts::Frame g = dataset_->frame(set_->tracklets.back().frames.front().keyframe, true);
  EXPECT_TRUE(g.points.xyz == f.points.xyz);
}

TEST_F(RealFrameFrames, SixCamerasWithTheirOwnPosesAndPaths) {
  const sot::contracts::Frame f = dataset_->frame(set_->tracklets.front().frames.front().keyframe, false);
  EXPECT_EQ(f.num_points(), 0u);
  ASSERT_EQ(f.cameras.size(), 6u);
  // The release's camera ids 0-5 (PROTOCOL section 5).
  const char* const expected_order[6] = {"CAM_FRONT", "CAM_FRONT_RIGHT", "CAM_BACK_RIGHT",
                                         "CAM_BACK", "CAM_BACK_LEFT", "CAM_FRONT_LEFT"};
  for (std::size_t c = 0; c < 6; ++c) {
    const auto& cam = f.cameras[c];
    EXPECT_EQ(cam.channel, expected_order[c]);
    EXPECT_EQ(cam.width, 1600);
    EXPECT_EQ(cam.height, 900);
    EXPECT_TRUE(std::filesystem::exists(cam.image_path)) << cam.image_path;
    EXPECT_EQ(cam.mask_path, scratch_->str() + "/masks/" + cam.channel + "/" +
                                 std::filesystem::path(cam.image_path).stem().string() + ".json");
    EXPECT_NE(cam.timestamp, f.timestamp);  // each camera at its own time
    const auto& sd = dataset_->tables().sample_data[static_cast<std::size_t>(dataset_->keyframe(0, cam.channel))];
    EXPECT_EQ(cam.sample_data_token, sd.token);
    EXPECT_EQ(cam.intrinsic, *dataset_->tables().calibrated_sensor[static_cast<std::size_t>(sd.calibrated_sensor_index)].camera_intrinsic);
    EXPECT_GT(cam.intrinsic(0, 0), 500.0);
    EXPECT_EQ(cam.intrinsic(2, 2), 1.0);
    // The ego pose is the camera's, not the LiDAR's: the ego moved between the two timestamps.
    EXPECT_GT((cam.ego2global.translation() - f.ego2global.translation()).norm(), 1e-4) << cam.channel;
    EXPECT_LT((cam.ego2global.translation() - f.ego2global.translation()).norm(), 1.0) << cam.channel;
  }
  EXPECT_EQ(f.cameras[0].sample_data_token.str(), "e3d495d4ac534d54b321f50006683844");
}

TEST_F(RealFrameFrames, CuesAreFlaggedAndTheFirstBoxIsSeparate) {
  const Tracklet& t = set_->tracklets.front();
  sot::contracts::Frame f = dataset_->frame(t.frames.front().keyframe, true);
  const std::size_t raw = f.num_points();
  Eigen::Matrix3Xd cues(3, 2);
  cues << 1, 2, 3, 4, 5, 6;
  f.append_cues(cues);
  EXPECT_EQ(f.num_points(), raw + 2);
  EXPECT_EQ(f.num_cues(), 2u);
  EXPECT_EQ(f.source[raw - 1], sot::contracts::PointSource::raw);
  EXPECT_EQ(f.source[raw], sot::contracts::PointSource::cue);
  EXPECT_EQ(f.points.xyz.col(static_cast<Eigen::Index>(raw) + 1), Eigen::Vector3d(2, 4, 6));
  EXPECT_TRUE(f.points.intensity.empty());  // cues have no intensity
  const sot::contracts::FirstBox first = sot::contracts::first_box(t);
  EXPECT_EQ(first.tracklet, t.instance_token);
  EXPECT_EQ(first.category, t.category);
  EXPECT_EQ(first.sample, t.frames.front().sample_token);
  EXPECT_EQ(first.box.center, t.frames.front().gt_box.center);
}

TEST_F(RealFrameFrames, MissingScanNamesTheFileAndTheSampleData) {
  const sot::testing::ScratchDir copy("real-frame-missing");
  std::filesystem::copy(scratch_->str(), copy.str(), std::filesystem::copy_options::recursive);
  const Dataset d = Dataset::open(copy.str(), "v1.0-real-frame");
  const TrackletFrame& tf = set_->tracklets.front().frames.front();
  const Index lidar = sample_keyframe(d, static_cast<Index>(tf.keyframe)).lidar;
  std::filesystem::resize_file(d.path(lidar), 30);
  try {
    (void)d.frame(tf.keyframe, true);
    FAIL() << "no error";
  } catch (const sot::InputError& e) {
    EXPECT_EQ(e.file(), d.path(lidar));
    EXPECT_EQ(e.where(), "sample_data " + d.tables().sample_data[static_cast<std::size_t>(lidar)].token.str());
  }
}

}  // namespace

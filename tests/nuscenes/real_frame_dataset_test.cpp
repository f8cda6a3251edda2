// The real nuScenes keyframe as a one-sample devkit-format dataset: written with the table writer,
// read back with the reader, and checked through the tracklet path against the known answers.
#include <gtest/gtest.h>

#include <filesystem>

#include "datasets/nuscenes/tracklets.hpp"
#include "tests/support/real_frame_dataset.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/input_error.hpp"

namespace {

using namespace sot::nuscenes;

class RealFrameDataset : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new sot::testing::ScratchDir("real-frame");
    root_ = scratch_->str();
    const Tables t = sot::testing::real_frame_tables();
    write_tables(t, root_, "v1.0-real-frame");
    sot::testing::copy_real_frame_files(root_, t);
    dataset_ = new Dataset(Dataset::open(root_, "v1.0-real-frame"));
  }
  static void TearDownTestSuite() {
    delete dataset_;
    delete scratch_;
  }
  static sot::testing::ScratchDir* scratch_;
  static std::string root_;
  static Dataset* dataset_;
};
sot::testing::ScratchDir* RealFrameDataset::scratch_ = nullptr;
std::string RealFrameDataset::root_;
Dataset* RealFrameDataset::dataset_ = nullptr;

TEST_F(RealFrameDataset, LoadsWithAllSevenChannels) {
  const auto& t = dataset_->tables();
  ASSERT_EQ(t.sample.size(), 1u);
  EXPECT_EQ(t.sample[0].token.str(), "ca9a282c9e77460f8360f564131a8af5");
  EXPECT_EQ(t.sample_annotation.size(), 69u);
  EXPECT_NE(dataset_->keyframe(0, "LIDAR_TOP"), kNone);
  for (const auto& ch : taxonomy().camera_channels) EXPECT_NE(dataset_->keyframe(0, ch), kNone) << ch;
  EXPECT_EQ(t.sample_data[static_cast<std::size_t>(dataset_->keyframe(0, "CAM_FRONT"))].token.str(),
            "e3d495d4ac534d54b321f50006683844");
}

// Points in every box (global frame) through the dataset path equal the 69 num_lidar_pts.
TEST_F(RealFrameDataset, AnnotationCountsThroughTheDatasetPath) {
  const auto& t = dataset_->tables();
  const sot::PointCloud cloud = dataset_->load_lidar_global(dataset_->keyframe(0, "LIDAR_TOP"));
  ASSERT_EQ(cloud.size(), 34688);
  int matched = 0;
  for (const auto& a : t.sample_annotation) {
    sot::Box box;
    box.center = Eigen::Vector3d(a.translation[0], a.translation[1], a.translation[2]);
    box.wlh = Eigen::Vector3d(a.size[0], a.size[1], a.size[2]);
    box.orientation = sot::quaternion_wxyz(a.rotation);
    matched += sot::count_points_in_box(box, cloud.xyz) == a.num_lidar_pts;
  }
  EXPECT_EQ(matched, 69);
}

TEST_F(RealFrameDataset, KeyframeByTokenAndTheSmallestCamera) {
  // The contract's lookups: the one sample's keyframe by its token, and the cameras' full-size image.
  const auto& samples = dataset_->tables().sample;
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_EQ(dataset_->keyframe_of(samples[0].token), 0u);
  EXPECT_EQ(sot::testing::input_error_of([&] { dataset_->keyframe_of(sot::make_token("other", 1)); }),
            dataset_->table_path("sample") + ": " + sot::make_token("other", 1).str() + ": no sample with this token");
  EXPECT_EQ(dataset_->smallest_camera_image().width, 1600);
  EXPECT_EQ(dataset_->smallest_camera_image().height, 900);
}

TEST_F(RealFrameDataset, TrackletsOfTheFrame) {
  // scene-0061 is a mini_train scene; every tracking-category box with >= 1 point is a tracklet.
  const TrackletSet set = build_tracklets(*dataset_, {"mini_train", {}});
  int expected = 0;
  const auto& t = dataset_->tables();
  for (std::size_t i = 0; i < t.instance.size(); ++i) {
    const std::string& name = t.category[t.instance[i].category_index].name;
    const bool tracked = name == "vehicle.car" || name == "vehicle.truck" || name == "vehicle.trailer" ||
                         name == "vehicle.bus.rigid" || name == "vehicle.bicycle" || name == "vehicle.motorcycle" ||
                         name == "human.pedestrian.adult";
    expected += tracked && t.sample_annotation[i].num_lidar_pts >= 1;
  }
  EXPECT_EQ(set.fingerprint.total_tracklets(), expected);
  EXPECT_GT(expected, 20);
  for (const auto& tr : set.tracklets) {
    ASSERT_EQ(tr.frames.size(), 1u);
    const sot::PointCloud cloud = load_frame_cloud(*dataset_, tr.frames[0]);
    EXPECT_EQ(sot::count_points_in_box(tr.frames[0].gt_box, cloud.xyz), tr.frames[0].num_lidar_pts);
  }
  EXPECT_EQ(build_tracklets(*dataset_, {"val", {}}).fingerprint.total_tracklets(), 0);
}

}  // namespace

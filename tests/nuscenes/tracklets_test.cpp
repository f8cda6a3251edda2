// The tracklet rule of PROTOCOL section 2 on the hand-written dataset (tests/data/handmade/README.md).
#include <gtest/gtest.h>

#include <filesystem>

#include "datasets/nuscenes/keyframes.hpp"
#include "datasets/nuscenes/tracklets.hpp"
#include "src/core/error.hpp"
#include "tests/support/handmade_dataset.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

using namespace sot::nuscenes;

const Dataset& handmade() { return sot::testing::handmade_dataset(); }

const Tracklet* find(const TrackletSet& set, const std::string& category, std::size_t frames) {
  for (const auto& t : set.tracklets)
    if (t.category == category && t.frames.size() == frames) return &t;
  return nullptr;
}

TEST(Tracklets, ValFingerprintFollowsTheRule) {
  const TrackletSet set = build_tracklets(handmade(), {"val", {}});
  const auto& fp = set.fingerprint;
  EXPECT_EQ(fp.per_category.at("Car").tracklets, 2);
  EXPECT_EQ(fp.per_category.at("Car").frames, 6);
  EXPECT_EQ(fp.per_category.at("Pedestrian").tracklets, 2);
  EXPECT_EQ(fp.per_category.at("Pedestrian").frames, 4);
  EXPECT_EQ(fp.per_category.at("Truck").tracklets, 1);
  EXPECT_EQ(fp.per_category.at("Truck").frames, 2);
  EXPECT_EQ(fp.per_category.at("Bicycle").frames, 3);
  EXPECT_EQ(fp.per_category.at("Motorcycle").tracklets, 0);
  EXPECT_EQ(fp.per_category.at("Bus").tracklets, 0);
  EXPECT_EQ(fp.total_tracklets(), 6);
  EXPECT_EQ(fp.total_frames(), 15);
  EXPECT_EQ(fp.category_order.front(), "Car");
  // Categories come in paper order: Car, Pedestrian, Truck, ..., Bicycle.
  ASSERT_EQ(set.tracklets.size(), 6u);
  EXPECT_EQ(set.tracklets.front().category, "Car");
  EXPECT_EQ(set.tracklets.back().category, "Bicycle");
}

TEST(Tracklets, TrainAndAllSplits) {
  const auto train = build_tracklets(handmade(), {"train", {}}).fingerprint;
  EXPECT_EQ(train.per_category.at("Bus").frames, 2);
  EXPECT_EQ(train.per_category.at("Motorcycle").frames, 2);
  EXPECT_EQ(train.total_tracklets(), 2);
  EXPECT_EQ(train.total_frames(), 4);
  const auto all = build_tracklets(handmade(), {"all", {}}).fingerprint;
  EXPECT_EQ(all.total_tracklets(), 8);
  EXPECT_EQ(all.total_frames(), 19);
  const auto custom = build_tracklets(handmade(), {"custom", {"scene-0001"}}, {"Bus"}).fingerprint;
  EXPECT_EQ(custom.total_frames(), 2);
  EXPECT_EQ(custom.category_order, std::vector<std::string>{"Bus"});
}

TEST(Tracklets, LaterZeroPointFramesStayAndGapsFollowNext) {
  const TrackletSet set = build_tracklets(handmade(), {"val", {}});
  const Tracklet* ped = find(set, "Pedestrian", 3);
  ASSERT_NE(ped, nullptr);
  EXPECT_EQ(ped->frames[1].num_lidar_pts, 0);
  const Tracklet* truck = find(set, "Truck", 2);
  ASSERT_NE(truck, nullptr);
  // The gap: frames are samples A0 and A2, 1 s apart.
  EXPECT_EQ(truck->frames[1].timestamp - truck->frames[0].timestamp, 1000000);
  // The instance starting in val and continuing into a train scene keeps every frame.
  int spanning = 0;
  for (const auto& t : set.tracklets) spanning += t.category == "Car" && t.frames.size() == 3 && t.scene_name == "scene-0003";
  EXPECT_EQ(spanning, 2);
}

TEST(Tracklets, FramesCarryLidarKeyframeCamerasAndGlobalBox) {
  const Dataset& d = handmade();
  const TrackletSet set = build_tracklets(d, {"val", {}}, {"Car"});
  for (const auto& t : set.tracklets) {
    for (const auto& f : t.frames) {
      const KeyframeRefs k = sample_keyframe(d, static_cast<Index>(f.keyframe));
      ASSERT_NE(k.lidar, kNone);
      EXPECT_EQ(d.channel(k.lidar), "LIDAR_TOP");
      EXPECT_TRUE(d.tables().sample_data[static_cast<std::size_t>(k.lidar)].is_key_frame);  // never the sweep
      EXPECT_EQ(static_cast<std::size_t>(d.tables().sample_data[static_cast<std::size_t>(k.lidar)].sample_index), f.keyframe);
      EXPECT_EQ(k.sample_token, f.sample_token);
      ASSERT_NE(k.cameras[0], kNone);
      EXPECT_EQ(d.channel(k.cameras[0]), "CAM_FRONT");
      for (int c = 1; c < 6; ++c) EXPECT_EQ(k.cameras[static_cast<std::size_t>(c)], kNone);  // the dataset has CAM_FRONT only
      // Every annotation's count equals the points of its keyframe cloud in its box (global frame).
      const sot::PointCloud cloud = load_frame_cloud(d, f);
      EXPECT_EQ(sot::count_points_in_box(f.gt_box, cloud.xyz), f.num_lidar_pts);
      EXPECT_GT(f.ego_distance, 1.0);
      EXPECT_LT(f.ego_distance, 20.0);
    }
  }
}

TEST(Tracklets, GtCropIsOptInAndKeepsTheTarget) {
  const Dataset& d = handmade();
  const TrackletSet set = build_tracklets(d, {"val", {}}, {"Car"});
  const TrackletFrame& f = set.tracklets.front().frames.front();
  const sot::PointCloud full = load_frame_cloud(d, f);
  CloudOptions crop;
  crop.gt_crop = true;
  const sot::PointCloud cropped = load_frame_cloud(d, f, crop);
  EXPECT_LT(cropped.size(), full.size());  // the background ring at 60 m is cut
  EXPECT_EQ(sot::count_points_in_box(f.gt_box, cropped.xyz), f.num_lidar_pts);
}

TEST(Tracklets, BadSelectionsAreErrors) {
  try {
    build_tracklets(handmade(), {"valid", {}});
    FAIL();
  } catch (const sot::InputError& e) {
    EXPECT_EQ(e.where(), "split \"valid\"");
  }
  EXPECT_THROW(build_tracklets(handmade(), {"custom", {"scene-9999"}}), sot::InputError);
  EXPECT_THROW(build_tracklets(handmade(), {"val", {}}, {"Cars"}), sot::InputError);
}

TEST(Tracklets, TruncatedCloudNamesTheFileAndTheSampleData) {
  namespace fs = std::filesystem;
  const sot::testing::ScratchDir scratch("trunc");
  const fs::path root = scratch.path() / "handmade";
  fs::copy(sot::testing::handmade_root(), root, fs::copy_options::recursive);
  const Dataset d = Dataset::open(root.string(), "v1.0-handmade");
  const TrackletSet set = build_tracklets(d, {"val", {}}, {"Car"});
  const TrackletFrame& f = set.tracklets.front().frames.front();
  const Index lidar = sample_keyframe(d, static_cast<Index>(f.keyframe)).lidar;
  fs::resize_file(d.path(lidar), 33);
  try {
    load_frame_cloud(d, f);
    FAIL() << "no error";
  } catch (const sot::InputError& e) {
    EXPECT_EQ(e.file(), d.path(lidar));
    EXPECT_EQ(e.where(), "sample_data " + d.tables().sample_data[static_cast<std::size_t>(lidar)].token.str());
    EXPECT_NE(e.problem().find("33 bytes is not a multiple of 20"), std::string::npos) << e.what();
  }
}

TEST(Tracklets, FingerprintText) {
  const auto text = build_tracklets(handmade(), {"val", {}}).fingerprint.to_text();
  EXPECT_NE(text.find("dataset: v1.0-handmade  split: val"), std::string::npos) << text;
  EXPECT_NE(text.find("num_lidar_pts >= 1"), std::string::npos);
  EXPECT_NE(text.find("Total                 6         15"), std::string::npos) << text;
}

}  // namespace

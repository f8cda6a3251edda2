// The one keyframe builder (datasets/nuscenes/keyframes.hpp): the tracklets and the passes over
// scenes get the same keyframes, and a bad sample is one error naming it in both.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "datasets/nuscenes/keyframes.hpp"
#include "datasets/nuscenes/tracklets.hpp"
#include "src/core/error.hpp"
#include "tests/support/handmade_dataset.hpp"

namespace {

using namespace sot::nuscenes;

const Dataset& handmade() { return sot::testing::handmade_dataset(); }

TEST(Keyframes, ScenesAndTrackletsShareTheirKeyframesAndBoxes) {
  const Dataset& d = handmade();
  const TrackletSet set = build_tracklets(d, {"all", {}});
  std::vector<std::string> scenes;
  for (const auto& s : d.tables().scene) scenes.push_back(s.name);
  const std::vector<sot::contracts::Keyframe> keyframes = sample_keyframes(d, scenes);
  ASSERT_EQ(keyframes.size(), d.tables().sample.size());
  std::size_t checked = 0;
  for (const Tracklet& t : set.tracklets)
    for (const TrackletFrame& f : t.frames)
      for (const sot::contracts::Keyframe& k : keyframes) {
        if (k.keyframe != f.keyframe) continue;
        EXPECT_EQ(k.sample_token, f.sample_token);
        EXPECT_EQ(k.timestamp, f.timestamp);
        bool found = false;
        for (const AnnotatedBox& b : k.boxes)
          if (b.token == f.annotation_token) {
            found = true;
            EXPECT_TRUE(b.box.center == f.gt_box.center && b.box.orientation.coeffs() == f.gt_box.orientation.coeffs());
          }
        EXPECT_TRUE(found) << f.annotation_token.str();
        ++checked;
      }
  EXPECT_GT(checked, 0u);
  EXPECT_TRUE(sample_keyframes(d, {"no-such-scene"}).empty());
}

TEST(Keyframes, ASampleWithoutLidarOrABadRotationIsOneErrorForEveryCaller) {
  const Dataset& d = handmade();
  std::vector<std::string> scenes;
  for (const auto& s : d.tables().scene) scenes.push_back(s.name);
  // No LIDAR_TOP keyframe for the first sample: the tracklets and the scene pass both name it.
  Tables t = d.tables();
  const Index sample = 0;
  for (auto& sd : t.sample_data)
    if (sd.sample_index == sample && d.channel(static_cast<Index>(&sd - t.sample_data.data())) == "LIDAR_TOP") sd.is_key_frame = false;
  const Dataset no_lidar(d.dataroot(), d.version(), t);
  for (const auto& run : {std::function<void()>([&] { (void)sample_keyframes(no_lidar, scenes); }),
                          std::function<void()>([&] { (void)sample_keyframe(no_lidar, sample); })}) {
    try {
      run();
      FAIL() << "a sample without LIDAR_TOP was taken";
    } catch (const sot::InputError& e) {
      EXPECT_EQ(e.where(), "sample " + t.sample[0].token.str());
      EXPECT_EQ(e.problem(), "no LIDAR_TOP keyframe sample_data for this sample");
    }
  }
  // A rotation that is not one: the annotation is named.
  Tables r = d.tables();
  r.sample_annotation[0].rotation = {0, 0, 0, 0};
  const Dataset bad_rotation(d.dataroot(), d.version(), r);
  try {
    (void)sample_keyframes(bad_rotation, scenes);
    FAIL() << "a zero quaternion was taken";
  } catch (const sot::InputError& e) {
    EXPECT_EQ(e.where(), "token " + r.sample_annotation[0].token.str() + ": field \"rotation\"");
  }
}

}  // namespace

// The cue generator on a dataset that is not nuScenes (tests/support/memory_dataset.hpp), through
// the dataset contract: oracle masks are drawn from its annotated boxes with its mask label, and
// their cues lie on the car.
#include <gtest/gtest.h>

#include "src/cues/keyframe_cues.hpp"
#include "tests/support/memory_dataset.hpp"

namespace {

using sot::testing::MemoryDataset;

TEST(MemoryDatasetCues, OracleCuesComeFromTheDatasetsBoxesAndLieOnTheCar) {
  const MemoryDataset d;
  sot::masks::MaskSource oracle;
  oracle.kind = sot::masks::MaskSource::Kind::oracle;
  const std::size_t k = 3;
  const std::vector<sot::masks::OracleBox> boxes = sot::cues::mask_boxes({&d, k}, oracle);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_EQ(boxes[0].label, "car") << "the dataset's mask label of vehicle.car";
  const sot::contracts::Frame f = d.frame(k, true);
  const sot::cues::CueSet set = sot::cues::keyframe_cues(f, {&d, k}, oracle, {}, sot::cues::CueConfig{});
  ASSERT_FALSE(set.cues.empty());
  std::size_t on_car = 0;
  for (const auto& c : set.cues) on_car += MemoryDataset::car_box(k).contains(c.global_xyz, 1.2);
  EXPECT_GE(on_car * 10, set.cues.size() * 9) << on_car << " of " << set.cues.size() << " cues inside 1.2x the car's box";
  EXPECT_THROW((void)d.frame(MemoryDataset::kKeyframes, false), sot::InputError);
}

}  // namespace

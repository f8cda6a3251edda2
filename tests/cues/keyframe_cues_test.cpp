// The one way to a keyframe's cues (keyframe_cues.hpp) on the generated tiny dataset: the oracle
// boxes are the sample's annotated boxes and are looked up only for oracle masks; a frame of no
// dataset has none; cached and generated cues agree; the cue configuration's overrides go through
// the schema.
#include <gtest/gtest.h>

#include "src/core/error.hpp"
#include "src/cues/keyframe_cues.hpp"
#include "tests/cues/mask_export.hpp"
#include "tests/support/input_error.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/tiny_keyframes.hpp"

namespace {

using namespace sot;

const nuscenes::Dataset& tiny_dataset() { return sot::testing::tiny_keyframes().dataset; }

// The first keyframe with at least one annotated box.
std::size_t annotated() {
  const auto& k = sot::testing::tiny_keyframes().keyframes;
  for (std::size_t i = 0; i < k.size(); ++i)
    if (!k[i].boxes.empty()) return i;
  ADD_FAILURE() << "the tiny dataset has no annotated keyframe";
  return 0;
}

masks::MaskSource oracle() {
  masks::MaskSource s;
  s.kind = masks::MaskSource::Kind::oracle;
  return s;
}

TEST(KeyframeCues, OracleMasksDrawFromTheSamplesAnnotatedBoxesAndNoOtherSourceDoes) {
  const std::size_t i = annotated();
  const contracts::Keyframe& k = sot::testing::tiny_keyframes().keyframes[i];
  const cues::KeyframeOrigin origin{&tiny_dataset(), k.keyframe};
  const std::vector<masks::OracleBox> boxes = cues::mask_boxes(origin, oracle());
  const std::vector<masks::OracleBox> expected = sot::testing::tiny_keyframes().oracle_boxes(i);
  ASSERT_EQ(boxes.size(), expected.size());
  ASSERT_FALSE(boxes.empty());
  for (std::size_t b = 0; b < boxes.size(); ++b) {
    EXPECT_EQ(boxes[b].label, expected[b].label);
    EXPECT_EQ(boxes[b].annotation, expected[b].annotation);
    EXPECT_EQ(boxes[b].box.center, expected[b].box.center);
  }
  EXPECT_TRUE(cues::mask_boxes(origin, masks::MaskSource{}).empty()) << "mask files draw from no box";
  EXPECT_TRUE(cues::mask_boxes({}, masks::MaskSource{}).empty()) << "a frame of no dataset can still use mask files";
}

TEST(KeyframeCues, OracleMasksOfAFrameWithoutADatasetAreOneClearError) {
  EXPECT_EQ(sot::testing::input_error_of([] { (void)cues::mask_boxes({}, oracle()); }),
            "masks oracle: oracle masks need the frame's dataset and sample (their annotated boxes); this frame has none");
}

TEST(KeyframeCues, CachedAndGeneratedCuesAreBitIdenticalForOracleAndFileMasks) {
  const std::size_t i = annotated();
  const auto& t = sot::testing::tiny_keyframes();
  const cues::KeyframeOrigin origin{&tiny_dataset(), t.keyframes[i].keyframe};
  sot::testing::ScratchDir dir("keyframe-cues");
  cues::CueCache cache(dir.str() + "/cache");
  for (const masks::MaskSource& source : {masks::MaskSource{}, oracle()}) {
    const cues::CueSet generated = cues::keyframe_cues(t.frames[i], origin, source, {}, {});
    const cues::CueSet stored = cues::keyframe_cues(t.frames[i], origin, source, {}, {}, &cache);
    const cues::CueSet loaded = cues::keyframe_cues(t.frames[i], origin, source, {}, {}, &cache);
    sot::testing::expect_identical(stored, generated);
    sot::testing::expect_identical(loaded, generated);
    EXPECT_FALSE(generated.cues.empty());
  }
  EXPECT_EQ(cache.stats().hits, 2u);
}

TEST(CueOverrides, GivenKeysReplaceTheConfigurationsAndAbsentOnesKeepIt) {
  cues::CueConfig base;
  base.lambda = 7;
  base.k = 3;
  const cues::CueConfig same = cues::with_overrides(base, {}, "here");
  EXPECT_EQ(cues::to_json(same), cues::to_json(base));
  cues::CueOverrides o;
  o.strategy = 1;
  o.association = "median";
  o.seed = 9;
  const cues::CueConfig c = cues::with_overrides(base, o, "here");
  EXPECT_EQ(c.lambda, 7);
  EXPECT_EQ(c.k, 3);
  EXPECT_EQ(c.strategy, 1);
  EXPECT_EQ(c.association, "median");
  EXPECT_EQ(c.seed, 9u);
  cues::CueOverrides bad;
  bad.strategy = 4;
  const std::string error = sot::testing::input_error_of([&] { (void)cues::with_overrides(base, bad, "command line"); });
  EXPECT_NE(error.find("command line"), std::string::npos) << error;
  EXPECT_NE(error.find("strategy"), std::string::npos) << error;
}

}  // namespace

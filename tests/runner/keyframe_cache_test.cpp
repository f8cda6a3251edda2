// The run's keyframe cache (src/runner/keyframe_cache.hpp): a frame is made once while cached,
// least recently used frames go beyond the budget, a frame larger than the budget is not kept.
#include <gtest/gtest.h>

#include "src/runner/keyframe_cache.hpp"

namespace {

sot::contracts::Frame frame_with(std::int64_t timestamp) {
  sot::contracts::Frame f;
  f.timestamp = timestamp;
  return f;
}

TEST(KeyframeCache, MakesOnceAndDropsTheLeastRecentlyUsed) {
  const std::size_t one = sot::runner::frame_bytes(frame_with(0));
  sot::runner::KeyframeCache cache(2 * one);  // room for two frames
  int made = 0;
  const auto get = [&](std::int64_t sample, int variant) {
    return cache.get_or_make(sample, variant, [&] {
      ++made;
      return frame_with(sample * 10 + variant);
    })->timestamp;
  };
  EXPECT_EQ(get(1, -1), 9);
  EXPECT_EQ(get(1, -1), 9);
  EXPECT_EQ(made, 1);
  EXPECT_EQ(get(1, 0), 10);  // another variant of the same keyframe is another frame
  EXPECT_EQ(made, 2);
  EXPECT_EQ(get(1, -1), 9);  // (1, -1) is now the most recent
  EXPECT_EQ(get(2, -1), 19);  // drops (1, 0)
  EXPECT_EQ(made, 3);
  EXPECT_EQ(get(1, -1), 9);
  EXPECT_EQ(made, 3);
  EXPECT_EQ(get(1, 0), 10);
  EXPECT_EQ(made, 4);
  EXPECT_EQ(cache.hits(), 3u);
  EXPECT_EQ(cache.misses(), 4u);
}

TEST(KeyframeCache, ZeroBudgetKeepsNothing) {
  sot::runner::KeyframeCache cache(0);
  int made = 0;
  for (int i = 0; i < 3; ++i) (void)cache.get_or_make(1, -1, [&] {
      ++made;
      return frame_with(1);
    });
  EXPECT_EQ(made, 3);
}

}  // namespace

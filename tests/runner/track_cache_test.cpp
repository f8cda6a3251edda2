// The track cache (src/runner/track_cache.hpp): entries round-trip bit for bit and every damaged
// entry is refused; each key ingredient changes the key (tracker parameters and named files,
// variant, reference, seed, scan and mask bytes, the tracklet's data) and the labels do not; the
// external tracker has no key; the folder's errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "src/core/error.hpp"
#include "src/core/program_identity.hpp"
#include "src/runner/track_cache.hpp"
#include "src/trackers/registry.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;
using namespace sot;
using runner::CachedFrame;

using sot::testing::spit;

std::vector<CachedFrame> some_frames() {
  std::vector<CachedFrame> frames(3);
  for (int i = 0; i < 3; ++i) {
    frames[static_cast<std::size_t>(i)].box = Box::from_yaw({1.0 / 3 + i, -2.5e-17, 1e300}, {1.9, 4.1, 1.6}, 0.1 * i - 3.0);
    frames[static_cast<std::size_t>(i)].num_points_with_cues = i == 0 ? -1 : 17 * i;
  }
  return frames;
}

bool same(const std::vector<CachedFrame>& a, const std::vector<CachedFrame>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].box.center != b[i].box.center || a[i].box.wlh != b[i].box.wlh ||
        a[i].box.orientation.coeffs() != b[i].box.orientation.coeffs() || a[i].num_points_with_cues != b[i].num_points_with_cues)
      return false;
  return true;
}

TEST(TrackCacheEntry, RoundTripsBitForBit) {
  const Hash128 key{0x1234, 0xabcd};
  const auto frames = some_frames();
  const auto back = runner::decode_track_entry(runner::encode_track_entry(key, frames), key, frames.size());
  ASSERT_TRUE(back);
  EXPECT_TRUE(same(*back, frames));
}

TEST(TrackCacheEntry, EveryDamagedEntryIsRefused) {
  const Hash128 key{0x1234, 0xabcd};
  const std::string bytes = runner::encode_track_entry(key, some_frames());
  for (std::size_t n = 0; n < bytes.size(); ++n) EXPECT_FALSE(runner::decode_track_entry(bytes.substr(0, n), key, 3)) << "cut at " << n;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::string flipped = bytes;
    flipped[i] = static_cast<char>(flipped[i] ^ 0x04);
    EXPECT_FALSE(runner::decode_track_entry(flipped, key, 3)) << "byte " << i;
  }
  EXPECT_FALSE(runner::decode_track_entry(bytes + "x", key, 3));
  EXPECT_FALSE(runner::decode_track_entry(bytes, {0x1234, 0xabce}, 3)) << "another key";
  EXPECT_FALSE(runner::decode_track_entry(bytes, key, 4)) << "another frame count";
  EXPECT_TRUE(runner::decode_track_entry(bytes, key, 3));
}

const trackers::Registry& registered() {
  trackers::register_builtin_trackers();
  return trackers::registry();
}

struct TrackCacheKey : ::testing::Test {
  runner::ExperimentConfig config;
  runner::TrackerRun kalman{"kalman", "kalman", registered().at("kalman").normalise(nlohmann::json::object(), ""), {}};
  runner::CueVariant off, on = [] {
    runner::CueVariant v;
    v.label = "cues-on";
    v.cues = true;
    return v;
  }();
  Hash128 key(const runner::TrackerRun& run, const runner::CueVariant& variant, bool points = true) const {
    const auto k = runner::run_cache_key(run, variant, config, points);
    EXPECT_TRUE(k);
    return k.value_or(Hash128{});
  }
};

TEST_F(TrackCacheKey, RunKeyHasEveryIngredientButTheLabels) {
  const Hash128 base = key(kalman, on);
  runner::TrackerRun relabelled = kalman;
  relabelled.label = "other";
  runner::CueVariant on_relabelled = on;
  on_relabelled.label = "other";
  EXPECT_EQ(key(relabelled, on_relabelled), base);

  runner::TrackerRun params = kalman;
  params.params["prior_speed_mps"] = 2.5;
  EXPECT_NE(key(params, on), base);
  EXPECT_NE(key(kalman, off), base);
  runner::CueVariant lambda = on;
  lambda.config.lambda = on.config.lambda + 1;
  EXPECT_NE(key(kalman, lambda), base);
  runner::CueVariant seed = on;
  seed.config.seed = on.config.seed + 1;
  EXPECT_NE(key(kalman, seed), base);
  runner::CueVariant resolution = on;
  resolution.masks.width = 800;
  resolution.masks.height = 450;
  EXPECT_NE(key(kalman, resolution), base);
  // The segmentor run at 800x450 (a mask set) is another input than the full-size masks resized to 800x450.
  runner::CueVariant set = on;
  set.masks = masks::MaskSource::parse("files@800x450");
  EXPECT_NE(key(kalman, set), base);
  EXPECT_NE(key(kalman, set), key(kalman, resolution));
  runner::CueVariant set_resized = set;
  set_resized.masks.set_resolution("400x225");
  EXPECT_NE(key(kalman, set_resized), key(kalman, set));
  runner::CueVariant oracle = on;
  oracle.masks.kind = masks::MaskSource::Kind::oracle;
  EXPECT_NE(key(kalman, oracle), base);
  EXPECT_NE(key(kalman, on, /*points=*/false), base);
  config.reference = runner::ReferenceMode::previous_gt;
  EXPECT_NE(key(kalman, on), base);
  config.reference = runner::ReferenceMode::previous_result;
  config.seed = 3;
  EXPECT_NE(key(kalman, on), base);
  config.seed = 0;
  EXPECT_EQ(key(kalman, on), base);
}

TEST_F(TrackCacheKey, TheBytesOfAFileATrackerNamesAreInTheKey) {
  sot::testing::ScratchDir dir("track-cache-files");
  const std::string file = dir / "p.jsonl";
  spit(file, "a");
  runner::TrackerRun replay{"replay", "replay", trackers::registry().at("replay").normalise({{"predictions", file}}, ""), {}};
  const Hash128 a = key(replay, off, false);
  spit(file, "b");
  EXPECT_NE(key(replay, off, false), a);
  spit(file, "a");
  EXPECT_EQ(key(replay, off, false), a);
  fs::remove(file);  // the tracker itself reports a missing file: no key, no cache
  EXPECT_FALSE(runner::run_cache_key(replay, off, config, false));
}

TEST_F(TrackCacheKey, TheExternalTrackerHasNoKeyAndTheLearnedOnesDeclareTheirWeights) {
  const trackers::TrackerSpec& external = trackers::registry().at("external");
  EXPECT_FALSE(external.cacheable);
  const runner::TrackerRun run{"external", "external", external.normalise({{"command", {"python3", "x.py"}}}, ""), {}};
  EXPECT_FALSE(runner::run_cache_key(run, off, config, true));
  EXPECT_EQ(trackers::registry().at("replay").file_params, std::vector<std::string>{"predictions"});
  for (const char* name : {"p2p-lite", "m2track-lite"})
    if (const trackers::TrackerSpec* learned = trackers::registry().find(name)) {
      EXPECT_TRUE(learned->cacheable);
      EXPECT_EQ(learned->file_params, std::vector<std::string>{"weights"}) << name;
    }
  for (const char* name : {"kalman", "p2p-style", "m2track-style"}) EXPECT_TRUE(trackers::registry().at(name).cacheable) << name;
}

TEST(TrackCacheKeyframe, ScanAndMaskBytesAreInTheKeyframeParts) {
  sot::testing::ScratchDir dir("track-cache-keyframe");
  contracts::Frame frame;
  frame.sample_token = *Token::parse("0123456789abcdef0123456789abcdef");
  frame.lidar_path = dir / "scan.bin";
  spit(frame.lidar_path, std::string(40, 'a'));
  contracts::CameraView cam;
  cam.channel = "CAM_FRONT";
  cam.mask_path = dir / "mask.bin";
  spit(cam.mask_path, "mask");
  frame.cameras.push_back(cam);
  runner::CueVariant off, on;
  on.cues = true;
  const std::vector<runner::CueVariant> variants{off, on};

  const auto parts = runner::keyframe_key_parts(frame, true, variants, {});
  ASSERT_EQ(parts.size(), 3u);
  ASSERT_TRUE(parts[0] && parts[2]);
  EXPECT_FALSE(parts[1]) << "cues off: no mask part";
  const auto without_points = runner::keyframe_key_parts(frame, false, variants, {});
  spit(frame.lidar_path, std::string(39, 'a') + "b");
  const auto scan_changed = runner::keyframe_key_parts(frame, true, variants, {});
  EXPECT_NE(*scan_changed[0], *parts[0]);
  EXPECT_EQ(*scan_changed[2], *parts[2]);
  EXPECT_EQ(*runner::keyframe_key_parts(frame, false, variants, {})[0], *without_points[0]) << "scans not read: not in the key";
  spit(cam.mask_path, "masK");
  const auto mask_changed = runner::keyframe_key_parts(frame, true, variants, {});
  EXPECT_EQ(*mask_changed[0], *scan_changed[0]);
  EXPECT_NE(*mask_changed[2], *parts[2]);
  frame.cameras[0].intrinsic(0, 0) = 2.0;
  EXPECT_NE(*runner::keyframe_key_parts(frame, true, variants, {})[0], *mask_changed[0]) << "geometry";
  fs::remove(frame.lidar_path);
  fs::remove(cam.mask_path);
  const auto missing = runner::keyframe_key_parts(frame, true, variants, {});
  EXPECT_FALSE(missing[0]);
  EXPECT_FALSE(missing[2]);
}

TEST(TrackCacheTracklet, TheTrackletsDataIsInTheKey) {
  contracts::Tracklet t;
  t.instance_token = *Token::parse("00000000000000000000000000000001");
  t.category = "Car";
  t.frames.resize(2);
  t.frames[1].gt_box.center = {1, 2, 3};
  const std::vector<std::optional<Hash128>> p{Hash128{1, 2}, Hash128{3, 4}};
  const std::vector<const std::vector<std::optional<Hash128>>*> parts{&p, &p};
  const Hash128 run{5, 6};
  const auto base = runner::tracklet_cache_key(run, t, parts, std::nullopt);
  ASSERT_TRUE(base);
  EXPECT_NE(*runner::tracklet_cache_key(run, t, parts, std::size_t{0}), *base) << "the variant's mask part";
  EXPECT_NE(*runner::tracklet_cache_key({5, 7}, t, parts, std::nullopt), *base);
  auto moved = t;
  moved.frames[1].gt_box.center.x() += 1e-9;
  EXPECT_NE(*runner::tracklet_cache_key(run, moved, parts, std::nullopt), *base);
  auto category = t;
  category.category = "Truck";
  EXPECT_NE(*runner::tracklet_cache_key(run, category, parts, std::nullopt), *base);
  const std::vector<std::optional<Hash128>> other{Hash128{1, 3}, Hash128{3, 4}};
  EXPECT_NE(*runner::tracklet_cache_key(run, t, {&p, &other}, std::nullopt), *base) << "a keyframe's scan";
  const std::vector<std::optional<Hash128>> unreadable{std::nullopt, Hash128{3, 4}};
  EXPECT_FALSE(runner::tracklet_cache_key(run, t, {&p, &unreadable}, std::nullopt));
  EXPECT_FALSE(runner::tracklet_cache_key(run, t, {&p}, std::nullopt)) << "parts of another frame count";
}

TEST(TrackCacheFolder, StoresLoadsAndCountsRejectedEntries) {
  sot::testing::ScratchDir dir("track-cache-folder");
  runner::TrackCache cache(dir / "c");
  EXPECT_TRUE(fs::is_directory(dir / "c"));
  const Hash128 key{0x1234, 0xabcd};
  const std::string path = cache.entry_path("tok", key);
  EXPECT_EQ(fs::path(path).parent_path().filename(), key.hex().substr(0, 2));
  EXPECT_FALSE(cache.load(path, key, 3));
  cache.store(path, key, some_frames());
  const auto back = cache.load(path, key, 3);
  ASSERT_TRUE(back);
  EXPECT_TRUE(same(*back, some_frames()));
  spit(path, "SOTTRACK");
  EXPECT_FALSE(cache.load(path, key, 3));
  const runner::TrackCacheStats s = cache.stats();
  EXPECT_EQ(s.hits, 1u);
  EXPECT_EQ(s.stored, 1u);
  EXPECT_EQ(s.rejected, 1u);
  EXPECT_EQ(program_identity(), program_identity());
  EXPECT_EQ(compute_program_identity(), program_identity());
}

// A write that fails during a run (a full or read-only disk, here a file where the entry's folder
// should be) is a miss that is counted, never an exception that would end the run.
TEST(TrackCacheFolder, AWriteThatFailsIsCountedNotThrown) {
  sot::testing::ScratchDir dir("track-cache-fault");
  runner::TrackCache cache(dir / "c");
  const Hash128 key{0x1234, 0xabcd};
  const std::string path = cache.entry_path("tok", key);
  fs::create_directories(fs::path(path).parent_path().parent_path());  // the program's part
  spit(fs::path(path).parent_path(), "not a folder");
  EXPECT_NO_THROW(cache.store(path, key, some_frames()));
  EXPECT_NO_THROW(cache.store(path, key, some_frames()));
  EXPECT_FALSE(cache.load(path, key, 3));
  EXPECT_EQ(cache.stats().store_failures, 2u);
  EXPECT_EQ(cache.stats().stored, 0u);
}

TEST(TrackCacheFolder, AnEmptyNameOrAFileIsAnInputError) {
  sot::testing::ScratchDir dir("track-cache-bad");
  EXPECT_THROW(runner::TrackCache(""), InputError);
  spit(dir / "f", "x");
  EXPECT_THROW(runner::TrackCache(dir / "f"), InputError);
  EXPECT_THROW(runner::TrackCache(dir / "f/sub"), InputError);
}

}  // namespace

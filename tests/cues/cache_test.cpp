// The cue cache on the generated tiny dataset: loaded cues are bit-identical to generated ones; a
// changed configuration, mask file, scan, box or resolution never reads a stale entry; truncated
// or corrupt entries are regenerated; concurrent TBB tasks on the same keys corrupt nothing.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <functional>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/cues/cache.hpp"
#include "src/core/content_hash.hpp"
#include "datasets/nuscenes/keyframes.hpp"
#include "src/masks/mask_source.hpp"
#include "tests/cues/mask_export.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/tiny_keyframes.hpp"

namespace {

using namespace sot;
namespace fs = std::filesystem;

const sot::testing::TinyKeyframes& tiny() { return sot::testing::tiny_keyframes(); }

cues::CueSet generated(const contracts::Frame& f, const masks::MaskSource& s, const std::vector<masks::OracleBox>& boxes,
                       const cues::CueConfig& c) {
  return cues::generate_cues(f, masks::load_masks(f, s, boxes), c);
}

TEST(CueCache, LoadedCuesAreBitIdenticalToGenerated) {
  sot::testing::ScratchDir dir("cue-cache");
  cues::CueCache cache(dir.str() + "/cache");
  const masks::MaskSource files;
  cues::CueConfig config;
  config.seed = 5;
  std::size_t total = 0;
  for (std::size_t i = 0; i < tiny().frames.size(); ++i) {
    const auto& f = tiny().frames[i];
    const auto boxes = tiny().oracle_boxes(i);
    const cues::CueSet fresh = generated(f, files, boxes, config);
    const cues::CueSet first = cache.get_or_generate(f, files, boxes, config);
    const cues::CueSet second = cache.get_or_generate(f, files, boxes, config);
    sot::testing::expect_identical(fresh, first);
    sot::testing::expect_identical(fresh, second);
    total += fresh.cues.size();
  }
  EXPECT_GT(total, 1000u);
  EXPECT_EQ(cache.stats().generated, tiny().frames.size());
  EXPECT_EQ(cache.stats().hits, tiny().frames.size());
  EXPECT_EQ(cache.stats().rejected, 0u);
  // A second cache object on the same folder (a later run) reads every entry.
  cues::CueCache later(dir.str() + "/cache");
  for (std::size_t i = 0; i < tiny().frames.size(); ++i)
    sot::testing::expect_identical(later.get_or_generate(tiny().frames[i], files, tiny().oracle_boxes(i), config),
                              generated(tiny().frames[i], files, tiny().oracle_boxes(i), config));
  EXPECT_EQ(later.stats().hits, tiny().frames.size());
  EXPECT_EQ(later.stats().generated, 0u);
}

TEST(CueCache, ChangedConfigurationMasksScanOrBoxesNeverReadAStaleEntry) {
  sot::testing::ScratchDir dir("cue-cache-stale");
  cues::CueCache cache(dir.str());
  const contracts::Frame& f = tiny().frames.at(3);
  const auto boxes = tiny().oracle_boxes(3);
  masks::MaskSource files, oracle;
  oracle.kind = masks::MaskSource::Kind::oracle;
  const cues::CueConfig config;
  for (const auto& source : {files, oracle}) cache.get_or_generate(f, source, boxes, config);
  ASSERT_EQ(cache.stats().generated, 2u);

  // Each change: a miss (a new entry), and the cues of the changed input, not the stored ones.
  std::size_t expected_generated = 2;
  const auto expect_fresh = [&](const contracts::Frame& frame, const masks::MaskSource& source, const std::vector<masks::OracleBox>& b,
                                const cues::CueConfig& c, const char* what) {
    SCOPED_TRACE(what);
    const cues::CueSet got = cache.get_or_generate(frame, source, b, c);
    EXPECT_EQ(cache.stats().generated, ++expected_generated);
    sot::testing::expect_identical(got, generated(frame, source, b, c));
  };
  for (const auto& change : std::vector<std::function<void(cues::CueConfig&)>>{
           [](cues::CueConfig& c) { c.lambda = 119; }, [](cues::CueConfig& c) { c.seed = 1; },
           [](cues::CueConfig& c) { c.association = "robust"; }, [](cues::CueConfig& c) { c.strategy = 1; },
           [](cues::CueConfig& c) { c.score_threshold = 0.3; }, [](cues::CueConfig& c) { c.classes = {"car"}; }}) {
    cues::CueConfig c = config;
    change(c);
    expect_fresh(f, files, boxes, c, "config");
  }
  masks::MaskSource half = files;
  half.width = 800;
  half.height = 450;
  expect_fresh(f, half, boxes, config, "resolution");

  // A changed mask file: the same path, one instance fewer and another score.
  sot::testing::ScratchDir masks_dir("cue-cache-masks");
  contracts::Frame moved = f;
  for (auto& cam : moved.cameras) {
    const std::string copy = masks_dir.str() + "/" + cam.channel + ".json";
    fs::copy_file(cam.mask_path, copy);
    cam.mask_path = copy;
  }
  cache.get_or_generate(moved, files, boxes, config);  // the same bytes elsewhere: a hit
  EXPECT_EQ(cache.stats().generated, expected_generated);
  std::size_t changed_camera = 0;
  while (masks::read_mask_file(moved.cameras[changed_camera].mask_path).instances.size() < 2) ++changed_camera;
  masks::MaskFile edited = masks::read_mask_file(moved.cameras[changed_camera].mask_path);
  edited.instances.erase(edited.instances.begin());
  masks::write_mask_file(moved.cameras[changed_camera].mask_path, edited);
  expect_fresh(moved, files, boxes, config, "mask file");

  contracts::Frame scan = f;
  scan.sensor_points.xyz(0, 17) += 1e-9;
  expect_fresh(scan, files, boxes, config, "scan");

  contracts::Frame pose = f;
  pose.cameras[0].ego2global.translation().x() += 0.01;
  expect_fresh(pose, files, boxes, config, "camera pose");

  auto moved_boxes = boxes;
  ASSERT_FALSE(moved_boxes.empty());
  moved_boxes[0].box.center.x() += 0.5;
  expect_fresh(f, oracle, moved_boxes, config, "oracle box");
  auto relabelled = boxes;
  relabelled[0].label = "truck";
  expect_fresh(f, oracle, relabelled, config, "oracle label");
  EXPECT_EQ(cache.stats().hits, 1u);
}

TEST(CueCache, TruncatedOrCorruptEntriesAreRegeneratedNotTrusted) {
  sot::testing::ScratchDir dir("cue-cache-corrupt");
  cues::CueCache cache(dir.str());
  const contracts::Frame& f = tiny().frames.at(5);
  const auto boxes = tiny().oracle_boxes(5);
  const masks::MaskSource files;
  const cues::CueConfig config;
  const cues::CueSet fresh = cache.get_or_generate(f, files, boxes, config);
  ASSERT_GT(fresh.cues.size(), 0u);
  const Hash128 key = cues::cue_cache_key(f, files, boxes, config);
  const std::string path = cache.entry_path(f, key);
  const std::string intact = read_file(path);
  ASSERT_TRUE(cues::decode_cue_entry(intact, key).has_value());

  // Every truncation (a step of 7 bytes keeps it quick), every single flipped byte of a sample, other keys.
  for (std::size_t n = 0; n < intact.size(); n += 7) EXPECT_FALSE(cues::decode_cue_entry(intact.substr(0, n), key).has_value()) << n;
  for (std::size_t at = 0; at < intact.size(); at += intact.size() / 97 + 1) {
    std::string bad = intact;
    bad[at] = static_cast<char>(bad[at] ^ 0x5A);
    EXPECT_FALSE(cues::decode_cue_entry(bad, key).has_value()) << at;
  }
  EXPECT_FALSE(cues::decode_cue_entry(intact, {key.lo + 1, key.hi}).has_value());
  EXPECT_FALSE(cues::decode_cue_entry(intact + "x", key).has_value());

  std::size_t rejected = 0;
  for (const std::string& bad : {intact.substr(0, intact.size() / 2), std::string(), std::string("garbage"),
                                 intact.substr(0, intact.size() - 1) + static_cast<char>(intact.back() ^ 1)}) {
    write_file_atomically(path, bad);
    sot::testing::expect_identical(cache.get_or_generate(f, files, boxes, config), fresh);
    EXPECT_EQ(cache.stats().rejected, ++rejected);
    EXPECT_EQ(read_file(path), intact);  // rewritten whole
  }
  EXPECT_EQ(cache.stats().hits, 0u);
}

TEST(CueCache, ConcurrentTasksOnTheSameKeysCorruptNothing) {
  sot::testing::ScratchDir dir("cue-cache-threads");
  const masks::MaskSource files;
  const cues::CueConfig config;
  const std::size_t keys = 4;
  std::vector<cues::CueSet> fresh;
  for (std::size_t i = 0; i < keys; ++i) fresh.push_back(generated(tiny().frames[i], files, {}, config));
  // Two cache objects on one folder (two runs at once) and 48 tasks, 12 per key, on 4 threads.
  cues::CueCache a(dir.str()), b(dir.str());
  std::vector<cues::CueSet> got(48);
  tbb::task_arena arena(4);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, got.size(), [&](std::size_t t) {
      got[t] = (t % 2 ? a : b).get_or_generate(tiny().frames[t % keys], files, {}, config);
    }, tbb::simple_partitioner());
  });
  for (std::size_t t = 0; t < got.size(); ++t) sot::testing::expect_identical(got[t], fresh[t % keys]);
  EXPECT_EQ(a.stats().rejected + b.stats().rejected, 0u);
  EXPECT_EQ(a.stats().hits + a.stats().generated + b.stats().hits + b.stats().generated, got.size());
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(sot::program_cache_part(dir.str()))) {
    ++entries;
    EXPECT_EQ(e.path().extension(), ".cues") << e.path();  // no temporary file left
  }
  EXPECT_EQ(entries, keys);
  cues::CueCache later(dir.str());
  for (std::size_t i = 0; i < keys; ++i) sot::testing::expect_identical(later.get_or_generate(tiny().frames[i], files, {}, config), fresh[i]);
  EXPECT_EQ(later.stats().hits, keys);
}

TEST(CueCache, AFileWhereTheFolderShouldBeIsAnInputError) {
  sot::testing::ScratchDir dir("cue-cache-file");
  const std::string file = dir.str() + "/plain";
  std::ofstream(file) << "x";
  EXPECT_THROW(cues::CueCache{file}, InputError);
  EXPECT_THROW(cues::CueCache{""}, InputError);
  // probed when made, not at the first store: a folder that cannot be created is an error now
  EXPECT_THROW(cues::CueCache{file + "/sub"}, InputError);
}

TEST(CueCache, AWriteThatFailsIsCountedNotThrown) {
  sot::testing::ScratchDir dir("cue-cache-fault");
  cues::CueCache cache(dir.str() + "/c");
  const Hash128 key{7, 9};
  const std::string path = dir.str() + "/c/plain/entry.cues";
  std::ofstream(dir.str() + "/c/plain") << "x";  // a file where a folder of the path should be
  EXPECT_NO_THROW(cache.store(path, key, cues::CueSet{}));
  EXPECT_EQ(cache.stats().store_failures, 1u);
  EXPECT_FALSE(cache.load(path, key));
}

}  // namespace

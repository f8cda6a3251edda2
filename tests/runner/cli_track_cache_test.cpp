// `sotbench run --track-cache DIR` on the generated tiny dataset: a cold and a warm cache, on 1 and
// 2 threads, give the predictions of a run without the cache byte for byte; another experiment
// reads only the runs it shares; every key ingredient changed is a miss (tracker parameters, a file
// a tracker names, the variant's cue configuration, the reference mode, the seed, a rewritten
// scan); a corrupt entry is recomputed; the external tracker is never cached.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/core/atomic_file.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;
using sot::testing::run_command;
using sot::testing::kBin;

using sot::testing::spit;

// kalman twice (two parameter sets), cues off and on (mask files): the scans and masks are read.
// Two categories keep it fast (a few tracklets, four runs each).
nlohmann::json base_config(const std::string& dataroot) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "dataset": {"version": "v1.0-synth-tiny"}, "split": "all", "categories": ["Truck", "Pedestrian"],
    "trackers": [{"name": "kalman"}, {"name": "kalman", "label": "kalman-moving", "params": {"prior_speed_mps": 1.0}}],
    "variants": [{"cues": false}, {"cues": true, "masks": "files", "config": {"lambda": 40}}]})");
  j["dataset"]["dataroot"] = dataroot;
  return j;
}

struct Outcome {
  int exit_code = -1;
  std::string output, predictions;
  nlohmann::json summary;  ///< track_cache.json
  std::size_t runs() const { return summary.value("tracklet_runs", std::size_t{0}); }
  std::size_t hits() const { return summary.value("hits", std::size_t{0}); }
  std::size_t stored() const { return summary.value("stored", std::size_t{0}); }
};

struct CliTrackCache : ::testing::Test {
  sot::testing::ScratchDir dir{"cli-track-cache"};
  int n = 0;

  /// Runs `config` into a new folder, with the cache folder `cache` ("" = none).
  Outcome run(const nlohmann::json& config, const std::string& cache, int threads = 2) {
    const std::string name = "run" + std::to_string(n++);
    const std::string config_path = dir / (name + ".json"), out = dir / name;
    spit(config_path, config.dump(2));
    std::string command = kBin + " run --config " + config_path + " --out " + out + " --threads " + std::to_string(threads);
    if (!cache.empty()) command += " --track-cache " + cache;
    const auto r = run_command(command);
    Outcome o{r.exit_code, r.output, (fs::exists(out + "/predictions.jsonl") ? sot::read_file(out + "/predictions.jsonl") : std::string()), nlohmann::json::object()};
    if (fs::exists(out + "/track_cache.json")) o.summary = nlohmann::json::parse(sot::read_file(out + "/track_cache.json"));
    return o;
  }
  std::size_t entries(const std::string& cache) const {
    std::size_t count = 0;
    for (const auto& e : fs::recursive_directory_iterator(cache)) count += e.path().extension() == ".track";
    return count;
  }
};

TEST_F(CliTrackCache, ColdAndWarmOnOneAndTwoThreadsGiveTheBytesOfNoCache) {
  const nlohmann::json config = base_config(SOTBENCH_TINY_ROOT);
  const Outcome plain = run(config, "", 1);
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  ASSERT_FALSE(plain.predictions.empty());
  EXPECT_FALSE(fs::exists(dir / "run0/track_cache.json"));

  const std::string cache = dir / "cache";
  const Outcome cold = run(config, cache, 2);
  ASSERT_EQ(cold.exit_code, 0) << cold.output;
  EXPECT_EQ(cold.predictions, plain.predictions);
  const std::size_t all = cold.runs();
  ASSERT_GE(all, 4u * 3);  // 2 trackers x 2 variants x tracklets
  EXPECT_EQ(cold.hits(), 0u);
  EXPECT_EQ(cold.stored(), all);
  EXPECT_EQ(entries(cache), all);
  EXPECT_NE(cold.output.find("track cache " + cache + ": 0 of " + std::to_string(all) + " tracklet x run(s) read from the cache"),
            std::string::npos)
      << cold.output;
  for (const int threads : {1, 2}) {
    const Outcome warm = run(config, cache, threads);
    ASSERT_EQ(warm.exit_code, 0) << warm.output;
    EXPECT_EQ(warm.predictions, plain.predictions) << threads << " thread(s)";
    EXPECT_EQ(warm.hits(), all);
    EXPECT_EQ(warm.stored(), 0u);
    EXPECT_NE(warm.output.find(std::to_string(all) + " of " + std::to_string(all) + " tracklet x run(s) read from the cache"),
              std::string::npos)
        << warm.output;
  }
  // Two processes at once on one empty cache folder: both write every entry (atomically), both
  // give the same bytes, no temporary file is left.
  const std::string shared = dir / "shared";
  spit(dir / "both.json", config.dump(2));
  const std::string one = kBin + " run --config " + (dir / "both.json") + " --threads 1 --track-cache " + shared + " --out ";
  const auto both = run_command("(" + one + (dir / "p1") + " >/dev/null 2>&1 & a=$!; " + one + (dir / "p2") +
                                " >/dev/null 2>&1 & b=$!; wait $a && wait $b)");
  ASSERT_EQ(both.exit_code, 0) << both.output;
  EXPECT_EQ(sot::read_file(dir / "p1/predictions.jsonl"), plain.predictions);
  EXPECT_EQ(sot::read_file(dir / "p2/predictions.jsonl"), plain.predictions);
  EXPECT_EQ(entries(shared), all);
  for (const auto& e : fs::recursive_directory_iterator(shared))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

TEST_F(CliTrackCache, AnotherExperimentReadsOnlyTheRunsItShares) {
  const std::string cache = dir / "cache";
  const Outcome first = run(base_config(SOTBENCH_TINY_ROOT), cache);
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const std::size_t tracklets = first.runs() / 4;
  // Shared: kalman (relabelled "k") on the cues-on variant (relabelled "with-cues"). Not shared:
  // kalman with another speed prior, and a variant with another lambda.
  nlohmann::json other = base_config(SOTBENCH_TINY_ROOT);
  other["trackers"] = nlohmann::json::parse(R"([{"name": "kalman", "label": "k"}, {"name": "kalman", "label": "k3", "params": {"prior_speed_mps": 3.0}}])");
  other["variants"] = nlohmann::json::parse(
      R"([{"label": "with-cues", "cues": true, "masks": "files", "config": {"lambda": 40}},
          {"label": "lambda-41", "cues": true, "masks": "files", "config": {"lambda": 41}}])");
  const Outcome plain = run(other, "");
  const Outcome cached = run(other, cache);
  ASSERT_EQ(cached.exit_code, 0) << cached.output;
  EXPECT_EQ(cached.predictions, plain.predictions);
  EXPECT_NE(cached.predictions.find(R"("tracker":"k","variant":"with-cues")"), std::string::npos);
  EXPECT_EQ(cached.hits(), tracklets);  // one run of four, every tracklet
  EXPECT_EQ(cached.stored(), 3 * tracklets);
}

TEST_F(CliTrackCache, EachKeyIngredientChangedIsAMiss) {
  // A copy of the dataset (hard links), so that a scan can be rewritten below.
  const fs::path root = dir.path() / "root";
  fs::copy(SOTBENCH_TINY_ROOT, root, fs::copy_options::recursive | fs::copy_options::create_hard_links);
  const nlohmann::json copy = base_config(root.string());
  const std::string cache = dir / "cache";
  const Outcome cold = run(copy, cache);
  ASSERT_EQ(cold.exit_code, 0) << cold.output;
  const std::size_t all = cold.runs();
  const auto changed = [&](const char* what, const nlohmann::json& patch, std::size_t hits) {
    nlohmann::json c = copy;
    c.merge_patch(patch);
    const Outcome o = run(c, cache);
    ASSERT_EQ(o.exit_code, 0) << what << ": " << o.output;
    EXPECT_EQ(o.hits(), hits) << what;
    EXPECT_EQ(o.stored(), all - hits) << what;
  };
  changed("tracker parameters", nlohmann::json::parse(R"({"trackers": [{"name": "kalman"},
      {"name": "kalman", "label": "kalman-moving", "params": {"prior_speed_mps": 2.0}}]})"), all / 2);
  changed("cue configuration", nlohmann::json::parse(R"({"variants": [{"cues": false},
      {"cues": true, "masks": "files", "config": {"lambda": 40, "strategy": 2}}]})"), all / 2);
  changed("reference mode", nlohmann::json::parse(R"({"reference": "previous_gt"})"), 0u);
  changed("seed", nlohmann::json::parse(R"({"seed": 7})"), 0u);

  // A scan rewritten (one coordinate's lowest byte changed): the tracklets through that keyframe
  // are run again, the others are read.
  fs::path scan;
  for (const auto& e : fs::directory_iterator(root / "samples" / "LIDAR_TOP")) scan = e.path();
  ASSERT_FALSE(scan.empty());
  std::string bytes = sot::read_file(scan.string());
  ASSERT_GT(bytes.size(), 20u);
  bytes[0] = static_cast<char>(bytes[0] ^ 1);
  fs::remove(scan);  // a hard link to the fixture: replaced, not edited
  spit(scan.string(), bytes);
  const Outcome after = run(copy, cache);
  ASSERT_EQ(after.exit_code, 0) << after.output;
  EXPECT_GT(after.hits(), 0u);
  EXPECT_GT(after.stored(), 0u);
  EXPECT_LT(after.stored(), all);
  EXPECT_EQ(after.stored() % 4, 0u) << "every run of a tracklet through the scan";
  EXPECT_EQ(after.predictions, run(copy, "").predictions);
}

TEST_F(CliTrackCache, AFileATrackerNamesIsInTheKey) {
  // replay plays back a predictions file: a rewritten file is a miss.
  const Outcome source = run(base_config(SOTBENCH_TINY_ROOT), "");
  ASSERT_EQ(source.exit_code, 0) << source.output;
  const std::string file = dir / "played.jsonl";
  spit(file, source.predictions);
  nlohmann::json replay = base_config(SOTBENCH_TINY_ROOT);
  replay["trackers"] = {{{"name", "replay"}, {"params", {{"predictions", file}, {"tracker", "kalman"}, {"variant", "cues-off"}}}}};
  replay["variants"] = nlohmann::json::parse(R"([{"cues": false}])");
  const std::string cache = dir / "cache";
  const Outcome cold = run(replay, cache), warm = run(replay, cache);
  ASSERT_EQ(warm.exit_code, 0) << warm.output;
  const std::size_t tracklets = cold.runs();
  EXPECT_GE(tracklets, 3u);
  EXPECT_EQ(cold.stored(), tracklets);
  EXPECT_EQ(warm.hits(), tracklets);
  EXPECT_EQ(warm.predictions, cold.predictions);
  // The same records for the played run, other bytes (the other runs' lines left out).
  std::string kept;
  for (std::size_t b = 0; b < source.predictions.size();) {
    const std::size_t e = source.predictions.find('\n', b) + 1;
    const std::string line = source.predictions.substr(b, e - b);
    if (line.find(R"("tracker":"kalman","variant":"cues-off")") != std::string::npos) kept += line;
    b = e;
  }
  ASSERT_LT(kept.size(), source.predictions.size());
  spit(file, kept);
  const Outcome rewritten = run(replay, cache);
  ASSERT_EQ(rewritten.exit_code, 0) << rewritten.output;
  EXPECT_EQ(rewritten.hits(), 0u);
  EXPECT_EQ(rewritten.stored(), tracklets);
  EXPECT_EQ(rewritten.predictions, cold.predictions);
}

TEST_F(CliTrackCache, ACorruptEntryIsRecomputed) {
  const nlohmann::json config = base_config(SOTBENCH_TINY_ROOT);
  const std::string cache = dir / "cache";
  const Outcome cold = run(config, cache);
  ASSERT_EQ(cold.exit_code, 0) << cold.output;
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(cache))
    if (e.path().extension() == ".track") files.push_back(e.path());
  ASSERT_GE(files.size(), 3u);
  std::sort(files.begin(), files.end());
  const std::string a = sot::read_file(files[0].string()), b = sot::read_file(files[1].string());
  spit(files[0].string(), a.substr(0, a.size() - 5));  // truncated
  std::string flipped = b;
  flipped[flipped.size() - 9] = static_cast<char>(flipped[flipped.size() - 9] ^ 0x10);  // a box coordinate: checksum mismatch
  spit(files[1].string(), flipped);
  spit(files[2].string(), "");  // empty
  const Outcome warm = run(config, cache);
  ASSERT_EQ(warm.exit_code, 0) << warm.output;
  EXPECT_EQ(warm.predictions, cold.predictions);
  EXPECT_EQ(warm.summary["rejected"], 3);
  EXPECT_EQ(warm.stored(), 3u);
  EXPECT_EQ(warm.hits(), cold.runs() - 3);
  EXPECT_EQ(sot::read_file(files[0].string()), a);  // rewritten whole
  EXPECT_EQ(sot::read_file(files[1].string()), b);
}

TEST_F(CliTrackCache, TheExternalTrackerIsNeverCached) {
  if (run_command("python3 -c 1").exit_code != 0) GTEST_SKIP() << "python3 not found";
  nlohmann::json config = base_config(SOTBENCH_TINY_ROOT);
  config["categories"] = {"Truck"};
  config["trackers"] = {{{"name", "kalman"}},
                        {{"name", "external"},
                         {"params", {{"command", {"python3", std::string(SOTBENCH_CONFIGS) + "/../scripts/external_client_stdlib.py"}}}}}};
  config["variants"] = nlohmann::json::parse(R"([{"cues": false}])");
  const std::string cache = dir / "cache";
  const Outcome plain = run(config, "");
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  for (int k = 0; k < 2; ++k) {
    const Outcome o = run(config, cache);
    ASSERT_EQ(o.exit_code, 0) << o.output;
    EXPECT_EQ(o.predictions, plain.predictions);
    const std::size_t tracklets = o.runs() / 2;
    EXPECT_GE(tracklets, 1u);
    EXPECT_EQ(o.hits(), k == 0 ? 0u : tracklets) << "kalman's runs";
    EXPECT_EQ(o.summary["uncacheable"], tracklets) << "the external runs, every time";
    EXPECT_EQ(entries(cache), tracklets);
  }
}

}  // namespace

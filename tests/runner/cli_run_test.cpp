// `sotbench run` and `sotbench merge` on the generated tiny dataset: predictions byte-identical on
// 1 and 2 threads, after a SIGKILL and --resume, and after --shard i/N + merge; a tracklet with a
// corrupt scan is recorded in failures.json and counted in the report, and --strict stops at it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "src/core/atomic_file.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/same_files.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;
using namespace sot::testing;

// kalman, cues off and on (mask files): every scan and mask of the selection is read.
std::string config_text(const std::string& dataroot) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "dataset": {"version": "v1.0-synth-tiny"}, "split": "all", "categories": ["all"],
    "trackers": [{"name": "kalman"}, {"name": "kalman", "label": "kalman-moving", "params": {"prior_speed_mps": 1.0}}],
    "variants": [{"cues": false}, {"cues": true, "masks": "files", "config": {"lambda": 40}}]})");
  j["dataset"]["dataroot"] = dataroot;
  return j.dump(2);
}

struct CliRun : ::testing::Test {
  static inline sot::testing::ScratchDir* dir = nullptr;
  static inline std::string config, single;  // the reference run: 1 thread

  static void SetUpTestSuite() {
    dir = new sot::testing::ScratchDir("cli-run");
    config = *dir / "experiment.json";
    spit(config, config_text(SOTBENCH_TINY_ROOT));
    single = *dir / "single";
    const auto r = run_command(kBin + " run --config " + config + " --out " + single + " --threads 1");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() {
    delete dir;
    dir = nullptr;
  }
  static std::string run(const std::string& args) { return kBin + " run --config " + config + " " + args; }
};

TEST_F(CliRun, WritesRecordsOfEveryTrackerAndVariantAndTheReports) {
  const std::string predictions = sot::read_file(single + "/predictions.jsonl");
  for (const char* label : {"\"tracker\":\"kalman\",\"variant\":\"cues-off\"", "\"tracker\":\"kalman\",\"variant\":\"cues-on\"",
                            "\"tracker\":\"kalman-moving\",\"variant\":\"cues-on\"", "\"cues\":\"on\"", "\"lambda\":40",
                            "\"reference\":\"previous_result\"", "\"num_points_with_cues\":"})
    EXPECT_NE(predictions.find(label), std::string::npos) << label;
  const auto header = nlohmann::json::parse(sot::read_file(single + "/run.json"));
  EXPECT_EQ(header["shard"], "0/1");
  EXPECT_EQ(header["config"]["trackers"][1]["params"]["prior_speed_mps"], 1.0);
  EXPECT_GT(header["tracklets"].get<int>(), 8);
  // Every frame of every tracklet, four runs: the report's record count.
  const std::string report = sot::read_file(single + "/report/report.md");
  EXPECT_NE(report.find("kalman-moving [cues-on]"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(sot::read_file(single + "/failures.json"))["failed"], 0);
}

TEST_F(CliRun, TwoThreadsGiveTheSameBytes) {
  const std::string out = *dir / "two";
  const auto r = run_command(run("--out " + out + " --threads 2"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(same_bytes(out + "/predictions.jsonl", single + "/predictions.jsonl"));
  EXPECT_TRUE(same_bytes(out + "/failures.json", single + "/failures.json"));
  EXPECT_TRUE(report_without_paths(out + "/report/results.csv") == report_without_paths(single + "/report/results.csv"));
}

TEST_F(CliRun, CueCacheColdAndWarmGiveTheSameBytes) {
  // The cue cache (src/cues/cache.hpp) stores each keyframe's cues of the cues-on variant; the
  // second run reads them back. Both give the run without a cache byte for byte.
  const std::string cache = *dir / "cue-cache";
  for (const char* name : {"cold", "warm"}) {
    const std::string out = *dir / name;
    const auto r = run_command(run("--out " + out + " --threads 2 --cue-cache " + cache));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(same_bytes(out + "/predictions.jsonl", single + "/predictions.jsonl")) << name;
  }
  std::size_t entries = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(cache)) entries += e.path().extension() == ".cues";
  EXPECT_GT(entries, 10u);
}

TEST_F(CliRun, MasksOptionReplacesTheMaskFilesOfTheCueVariants) {
  // `--masks oracle` on the config (mask files) is the same run as the config written with oracle
  // masks: same predictions (the records' vars and points with cues differ from the mask files'),
  // and run.json records the source as run.
  std::string text = config_text(SOTBENCH_TINY_ROOT);
  const std::string from = R"("masks": "files")";
  ASSERT_NE(text.find(from), std::string::npos);
  const std::string oracle_config = *dir / "oracle.json";
  spit(oracle_config, text.replace(text.find(from), from.size(), R"("masks": "oracle")"));
  const std::string by_config = *dir / "oracle-config", by_option = *dir / "oracle-option";
  auto r = run_command(kBin + " run --config " + oracle_config + " --out " + by_config + " --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_command(run("--out " + by_option + " --threads 2 --masks oracle"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(same_bytes(by_option + "/predictions.jsonl", by_config + "/predictions.jsonl"));
  EXPECT_NE(sot::read_file(by_option + "/predictions.jsonl"), sot::read_file(single + "/predictions.jsonl"));
  EXPECT_NE(sot::read_file(by_option + "/predictions.jsonl").find(R"("masks":"oracle")"), std::string::npos);
  const auto header = nlohmann::json::parse(sot::read_file(by_option + "/run.json"));
  EXPECT_EQ(header["config"]["variants"][1]["masks"], "oracle");
  EXPECT_EQ(header["config"], nlohmann::json::parse(sot::read_file(by_config + "/run.json"))["config"]);
}

TEST_F(CliRun, MasksOptionOverAMaskSetReadsTheSourceResizedToTheSetsSize) {
  // A variant reading the segmentor's 800x450 run (files@800x450) has no counterpart in one other
  // source: `--masks oracle` gives it the oracle masks resized to 800x450, says so on stderr, and
  // its records name what ran.
  std::string text = config_text(SOTBENCH_TINY_ROOT);
  const std::string from = R"("masks": "files")";
  ASSERT_NE(text.find(from), std::string::npos);
  std::string set_text = text, oracle_text = text;
  const std::string set_config = *dir / "set.json", oracle_config = *dir / "oracle-800x450.json";
  spit(set_config, set_text.replace(set_text.find(from), from.size(), R"("masks": "files@800x450")"));
  spit(oracle_config, oracle_text.replace(oracle_text.find(from), from.size(), R"("masks": "oracle", "resolution": "800x450")"));
  const std::string by_set = *dir / "set", by_config = *dir / "oracle-800x450-config", by_option = *dir / "oracle-800x450-option";
  auto r = run_command(kBin + " run --config " + set_config + " --out " + by_set + " --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string set_predictions = sot::read_file(by_set + "/predictions.jsonl");
  EXPECT_NE(set_predictions.find(R"("masks":"files@800x450")"), std::string::npos);
  EXPECT_NE(set_predictions.find(R"("resolution":"800x450")"), std::string::npos);
  EXPECT_NE(set_predictions, sot::read_file(single + "/predictions.jsonl"));
  r = run_command(kBin + " run --config " + oracle_config + " --out " + by_config + " --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_command(kBin + " run --config " + set_config + " --out " + by_option + " --threads 2 --masks oracle");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("sotbench: note: --masks oracle: variant cues-on read the mask set files@800x450 (a segmentor run at 800x450); "
                          "it reads oracle resized to 800x450 instead"),
            std::string::npos)
      << r.output;
  EXPECT_TRUE(same_bytes(by_option + "/predictions.jsonl", by_config + "/predictions.jsonl"));
}

TEST_F(CliRun, ResumeAfterSigkillGivesTheSameBytes) {
  const std::string out = *dir / "killed";
  const std::size_t total = nlohmann::json::parse(sot::read_file(single + "/run.json"))["tracklets"].get<std::size_t>();
  // Killed once a few tracklets are finished (polling the part files), long before the end.
  run_command(std::string("(") + run("--out " + out + " --threads 1") + " >/dev/null 2>&1 & pid=$!; " + "while [ $(ls " + out +
              "/parts 2>/dev/null | grep -c 'jsonl$') -lt 3 ]; do sleep 0.02; done; kill -KILL $pid; wait $pid)");
  std::size_t parts = 0;
  for (const auto& e : fs::directory_iterator(out + "/parts")) parts += e.path().extension() == ".jsonl";
  ASSERT_GE(parts, 3u);
  ASSERT_LT(parts, total) << "the run finished before the kill: the test tested nothing";
  EXPECT_FALSE(fs::exists(out + "/predictions.jsonl"));
  // Without --resume the folder is refused; with it the run finishes with the same bytes.
  const auto refused = run_command(run("--out " + out));
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.output.find("pass --resume"), std::string::npos) << refused.output;
  const auto r = run_command(run("--out " + out + " --threads 2 --resume"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(std::string("(").append(std::to_string(parts)).append(" finished earlier)")), std::string::npos) << r.output;
  EXPECT_TRUE(same_bytes(out + "/predictions.jsonl", single + "/predictions.jsonl"));
  EXPECT_TRUE(same_bytes(out + "/failures.json", single + "/failures.json"));
  for (const auto& e : fs::directory_iterator(out + "/parts"))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  // Resuming with another config is refused.
  spit(*dir / "other.json", config_text(SOTBENCH_TINY_ROOT).replace(config_text(SOTBENCH_TINY_ROOT).find("40"), 2, "41"));
  const auto other = run_command(kBin + " run --config " + (*dir / "other.json") + " --out " + out + " --resume");
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.output.find("holds another run"), std::string::npos) << other.output;
}

TEST_F(CliRun, ShardsMergedAreTheSingleRun) {
  const std::string a = *dir / "shard0", b = *dir / "shard1", c = *dir / "shard2", merged = *dir / "merged";
  for (const auto& [out, shard] : {std::pair{a, "0/3"}, std::pair{b, "1/3"}, std::pair{c, "2/3"}}) {
    const auto r = run_command(run("--out " + out + " --shard " + shard));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("sotbench merge"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out + "/report"));
  }
  // The shards are disjoint and cover the run.
  const std::string all = sot::read_file(single + "/predictions.jsonl");
  EXPECT_EQ(sot::read_file(a + "/predictions.jsonl").size() + sot::read_file(b + "/predictions.jsonl").size() + sot::read_file(c + "/predictions.jsonl").size(),
            all.size());
  const auto missing = run_command(kBin + " merge " + a + " " + c + " --out " + merged);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("shards missing: 1/3"), std::string::npos) << missing.output;
  EXPECT_FALSE(fs::exists(merged));
  const auto twice = run_command(kBin + " merge " + a + " " + a + " " + b + " --out " + merged);
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_NE(twice.output.find("given twice"), std::string::npos) << twice.output;
  const auto r = run_command(kBin + " merge " + c + " " + a + " " + b + " --out " + merged);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(sot::read_file(merged + "/predictions.jsonl"), all);
  EXPECT_TRUE(same_bytes(merged + "/failures.json", single + "/failures.json"));
  EXPECT_TRUE(same_bytes(merged + "/run.json", single + "/run.json"));
  EXPECT_TRUE(report_without_paths(merged + "/report/results.csv") == report_without_paths(single + "/report/results.csv"));
  // The report names the merged predictions where they are, not the staging folder merge wrote them in.
  const std::string results = sot::read_file(merged + "/report/results.json");
  EXPECT_NE(results.find("\"" + merged + "/predictions.jsonl\""), std::string::npos) << results.substr(0, 2000);
  EXPECT_EQ(results.find(".partial-"), std::string::npos);
}

// Stored parts are checked on --resume and merge: a part edited in place, one cut at a line
// boundary, an empty one (a rename that reached the disk before the data) are computed again
// with one warning each, and the run ends with the uninterrupted bytes; merge names a bad part.
TEST_F(CliRun, UnsoundPartsAreRecomputedOnResumeAndNamedByMerge) {
  const std::string out = *dir / "unsound";
  fs::copy(single, out, fs::copy_options::recursive);
  fs::remove(out + "/predictions.jsonl");
  const auto part = [&](int t) {
    char name[32];
    std::snprintf(name, sizeof name, "/parts/%06d.jsonl", t);
    return out + name;
  };
  std::string edited = sot::read_file(part(0));
  const auto digit = edited.find_first_of("123456789", edited.find('\n'));
  ASSERT_NE(digit, std::string::npos);
  edited[digit] = edited[digit] == '9' ? '8' : static_cast<char>(edited[digit] + 1);
  spit(part(0), edited);
  std::string cut = sot::read_file(part(1));
  cut.erase(cut.rfind('\n', cut.size() - 2) + 1);
  spit(part(1), cut);
  spit(part(2), "");
  const auto r = run_command(run("--out " + out + " --threads 2 --resume"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(part(0) + ": checksum: the records differ from the header's checksum"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(part(1) + ": records: the header says"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(part(2) + ": is empty"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("computing tracklet 2 again"), std::string::npos) << r.output;
  EXPECT_TRUE(same_bytes(out + "/predictions.jsonl", single + "/predictions.jsonl"));
  EXPECT_TRUE(same_bytes(part(0), single + "/parts/000000.jsonl"));

  // merge: one error naming the part, and no --out left behind; the shard's --resume repairs it.
  const std::string a = *dir / "unsound-shard0", b = *dir / "unsound-shard1", merged = *dir / "unsound-merged";
  for (const auto& [folder, shard] : {std::pair{a, "0/2"}, std::pair{b, "1/2"}}) {
    const auto s = run_command(run("--out " + folder + " --shard " + shard));
    ASSERT_EQ(s.exit_code, 0) << s.output;
  }
  const std::string bad = b + "/parts/000001.jsonl";
  spit(bad, sot::read_file(bad) + "{\"extra\":1}\n");
  auto m = run_command(kBin + " merge " + a + " " + b + " --out " + merged);
  EXPECT_EQ(m.exit_code, 2) << m.output;
  EXPECT_NE(m.output.find(bad + ": records: the header says"), std::string::npos) << m.output;
  EXPECT_NE(m.output.find("--shard and --resume recomputes it"), std::string::npos) << m.output;
  EXPECT_FALSE(fs::exists(merged));
  ASSERT_EQ(run_command(run("--out " + b + " --shard 1/2 --resume")).exit_code, 0);
  m = run_command(kBin + " merge " + a + " " + b + " --out " + merged);
  ASSERT_EQ(m.exit_code, 0) << m.output;
  EXPECT_TRUE(same_bytes(merged + "/predictions.jsonl", single + "/predictions.jsonl"));
  EXPECT_EQ(m.output.find(".partial-"), std::string::npos) << "messages name the final folder: " << m.output;
  for (const auto& e : fs::directory_iterator(dir->path())) EXPECT_EQ(e.path().string().find(".partial-"), std::string::npos) << e.path();
}

// A run's identity is its inputs too: a file the config names (here replayed predictions) whose
// bytes change under the same path makes --resume and merge one error naming it.
TEST_F(CliRun, AnInputFileChangedSinceTheRunBeganIsNamedOnResumeAndMerge) {
  const std::string replayed = *dir / "replayed.jsonl", cfg = *dir / "replay.json";
  spit(replayed, sot::read_file(single + "/predictions.jsonl"));
  nlohmann::json j = nlohmann::json::parse(config_text(SOTBENCH_TINY_ROOT));
  j["trackers"] = {{{"name", "replay"}, {"params", {{"predictions", replayed}, {"tracker", "kalman"}, {"variant", "cues-off"}}}}};
  j["variants"] = {{{"cues", false}}};
  spit(cfg, j.dump());
  const std::string a = *dir / "replay0", b = *dir / "replay1", merged = *dir / "replay-merged";
  const auto first = run_command(kBin + " run --config " + cfg + " --out " + a + " --shard 0/2");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  ASSERT_TRUE(nlohmann::json::parse(sot::read_file(a + "/run.json"))["inputs"].contains("trackers[0].params.predictions"));
  spit(replayed, sot::read_file(single + "/predictions.jsonl") + "\n");  // the same records, other bytes
  const auto second = run_command(kBin + " run --config " + cfg + " --out " + b + " --shard 1/2");
  ASSERT_EQ(second.exit_code, 0) << second.output;
  const auto merge = run_command(kBin + " merge " + a + " " + b + " --out " + merged);
  EXPECT_EQ(merge.exit_code, 2);
  EXPECT_NE(merge.output.find(replayed + ": trackers[0].params.predictions: its bytes differ from those " + a + "/run.json records"),
            std::string::npos) << merge.output;
  EXPECT_FALSE(fs::exists(merged));
  const auto resume = run_command(kBin + " run --config " + cfg + " --out " + a + " --shard 0/2 --resume");
  EXPECT_EQ(resume.exit_code, 2);
  EXPECT_NE(resume.output.find(replayed + ": trackers[0].params.predictions: its bytes differ"), std::string::npos) << resume.output;
  EXPECT_NE(resume.output.find("resuming would mix predictions of two different inputs"), std::string::npos) << resume.output;
}

TEST_F(CliRun, AFailingTrackletIsRecordedAndCountedAndStrictStops) {
  // A copy of the dataset (hard links) whose first LIDAR_TOP scan is truncated.
  const fs::path root = dir->path() / "broken-root";
  fs::copy(SOTBENCH_TINY_ROOT, root, fs::copy_options::recursive | fs::copy_options::create_hard_links);
  std::vector<fs::path> scans;
  for (const auto& e : fs::directory_iterator(root / "samples" / "LIDAR_TOP")) scans.push_back(e.path());
  ASSERT_FALSE(scans.empty());
  std::sort(scans.begin(), scans.end());
  const fs::path broken = scans.front();
  const std::string bytes = sot::read_file(broken.string());
  fs::remove(broken);
  spit(broken.string(), bytes.substr(0, 10));
  spit(*dir / "broken.json", config_text(root.string()));

  const std::string out = *dir / "broken-out";
  const auto r = run_command(kBin + " run --config " + (*dir / "broken.json") + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto failures = nlohmann::json::parse(sot::read_file(out + "/failures.json"));
  ASSERT_GT(failures["failed"].get<int>(), 0);
  // Every run of a tracklet that sees the scan fails at the frame of the scan.
  EXPECT_EQ(failures["failed"].get<int>() % 4, 0);
  const auto& f = failures["failures"][0];
  EXPECT_NE(f["message"].get<std::string>().find(broken.filename().string()), std::string::npos) << f.dump();
  EXPECT_GE(f["frame"].get<int>(), 0);
  EXPECT_EQ(f["tracklet"].get<std::string>().size(), 32u);
  EXPECT_NE(r.output.find(std::string("note: ").append(std::to_string(failures["failed"].get<int>())).append(" tracklet x run(s) failed")), std::string::npos)
      << r.output;
  EXPECT_NE(sot::read_file(out + "/report/report.md").find("failed"), std::string::npos);
  // Their frames count as overlap 0: the mean is lower than the intact run's.
  EXPECT_FALSE(report_without_paths(out + "/report/results.csv") == report_without_paths(single + "/report/results.csv"));

  const auto strict = run_command(kBin + " run --config " + (*dir / "broken.json") + " --out " + (*dir / "strict-out") + " --strict");
  EXPECT_EQ(strict.exit_code, 2) << strict.output;
  EXPECT_NE(strict.output.find(broken.filename().string()), std::string::npos) << strict.output;
  // One error line (progress lines may precede it on a slow machine).
  std::size_t errors = 0;
  for (std::size_t p = strict.output.find("error:"); p != std::string::npos; p = strict.output.find("error:", p + 1)) ++errors;
  EXPECT_EQ(errors, 1u) << strict.output;
}

}  // namespace

// The fault suite: `sotbench run`, `merge` and `train` on a full file system and a read-only one
// (small tmpfs mounts: the suite needs root, which CI has; otherwise each test is skipped and says
// so), and killed (SIGKILL) at random points, then resumed: every outcome is compared byte for
// byte with an uninterrupted run. The kill points (a number of finished tracklets or training
// steps, then a few milliseconds) are drawn from a fixed seed and named in any failure.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/core/atomic_file.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/same_files.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;
using namespace sot::testing;

/// A tmpfs of `size` mounted at `dir` for the test's lifetime (read-only with `read_only`).
class Tmpfs {
 public:
  Tmpfs(const std::string& dir, const std::string& size, bool read_only = false) : dir_(dir) {
    fs::create_directories(dir);
    mounted_ = run_command("mount -t tmpfs -o size=" + size + (read_only ? ",ro" : "") + " tmpfs " + dir).exit_code == 0;
  }
  ~Tmpfs() {
    if (mounted_) run_command("umount " + dir_);
  }
  Tmpfs(const Tmpfs&) = delete;
  Tmpfs& operator=(const Tmpfs&) = delete;
  bool mounted() const { return mounted_; }
  /// More room (the user freed some space).
  bool grow(const std::string& size) const { return run_command("mount -o remount,size=" + size + " " + dir_).exit_code == 0; }

 private:
  std::string dir_;
  bool mounted_ = false;
};

/// Whether this process may mount a tmpfs (root, and a kernel that lets it).
bool can_mount(const std::string& scratch) {
  if (::geteuid() != 0) return false;
  const Tmpfs probe(scratch + "/mount-probe", "64k");
  return probe.mounted();
}

#define SKIP_WITHOUT_MOUNT()                                                                                              \
  if (!can_mount(dir->str())) GTEST_SKIP() << "needs root to mount a small tmpfs (CI runs as root): the full and read-only " \
                                              "file system cases are not run here"

/// Files whose name holds ".tmp." or ".partial-" below `folder`: what an unclean exit leaves.
std::vector<std::string> leftovers(const std::string& folder) {
  std::vector<std::string> out;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.find(".tmp.") != std::string::npos || name.find(".partial-") != std::string::npos) out.push_back(it->path().string());
  }
  return out;
}

/// Starts `command` in the background, SIGKILLs it after `seconds` (if it still runs) and waits.
void kill_after(const std::string& command, double seconds) {
  run_command("(" + command + " >/dev/null 2>&1 & pid=$!; sleep " + std::to_string(seconds) + "; kill -KILL $pid 2>/dev/null; wait $pid; true)");
}

/// Starts `command`, waits until the shell test `ready` holds (or the command ended), then
/// `seconds` more, SIGKILLs it and waits: a kill at a chosen point of its progress.
void kill_when(const std::string& command, const std::string& ready, double seconds) {
  run_command("(" + command + " >/dev/null 2>&1 & pid=$!; while ! " + ready + " && kill -0 $pid 2>/dev/null; do sleep 0.005; done; sleep " +
              std::to_string(seconds) + "; kill -KILL $pid 2>/dev/null; wait $pid; true)");
}

/// The shell test "FOLDER holds at least n part files".
std::string parts_at_least(const std::string& out, int n) {
  return "[ $(ls " + out + "/parts 2>/dev/null | grep -c 'jsonl$') -ge " + std::to_string(n) + " ]";
}

struct RunFaults : ::testing::Test {
  static inline sot::testing::ScratchDir* dir = nullptr;
  static inline std::string config, reference;  // kalman + p2p-style, cues off and on (mask files)

  static void SetUpTestSuite() {
    dir = new sot::testing::ScratchDir("faults");
    config = *dir / "experiment.json";
    nlohmann::json j = nlohmann::json::parse(R"({
      "dataset": {"version": "v1.0-synth-tiny"}, "split": "all",
      "trackers": [{"name": "kalman"}, {"name": "p2p-style"}],
      "variants": [{"cues": false}, {"cues": true, "masks": "files"}]})");
    j["dataset"]["dataroot"] = SOTBENCH_TINY_ROOT;
    spit(config, j.dump(2));
    reference = *dir / "reference";
    const auto r = run_command(run("--out " + reference));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() {
    delete dir;
    dir = nullptr;
  }
  static std::string run(const std::string& args) { return kBin + " run --config " + config + " --threads 2 " + args; }
  /// The run's predictions and failures equal the uninterrupted run's.
  static void expect_reference(const std::string& out) {
    EXPECT_TRUE(same_bytes(out + "/predictions.jsonl", reference + "/predictions.jsonl"));
    EXPECT_TRUE(same_bytes(out + "/failures.json", reference + "/failures.json"));
    EXPECT_TRUE(report_without_paths(out + "/report/results.csv") == report_without_paths(reference + "/report/results.csv"));
    EXPECT_EQ(leftovers(out), std::vector<std::string>{});
  }
};

TEST_F(RunFaults, RunOnAFullDiskFailsCleanlyThenResumesToTheSameBytes) {
  SKIP_WITHOUT_MOUNT();
  const std::string mount = *dir / "full-run";
  const Tmpfs disk(mount, "192k");
  ASSERT_TRUE(disk.mounted());
  const std::string out = mount + "/out";
  const auto full = run_command(run("--out " + out));
  EXPECT_EQ(full.exit_code, 2) << full.output;
  EXPECT_NE(full.output.find("No space left on device"), std::string::npos) << full.output;
  EXPECT_EQ(leftovers(out), std::vector<std::string>{}) << "temporary files of the failed writes";
  ASSERT_TRUE(disk.grow("32m"));
  const auto resumed = run_command(run("--out " + out + " --resume"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  expect_reference(out);
}

TEST_F(RunFaults, CachesOnAFullDiskAreMissesWithOneWarningEach) {
  SKIP_WITHOUT_MOUNT();
  const std::string cues = *dir / "full-cue-cache", tracks = *dir / "full-track-cache";
  const Tmpfs cue_disk(cues, "256k"), track_disk(tracks, "48k");
  ASSERT_TRUE(cue_disk.mounted() && track_disk.mounted());
  const std::string out = *dir / "full-caches";
  const auto r = run_command(run("--out " + out + " --cue-cache " + cues + "/c --track-cache " + tracks + "/t"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::size_t warnings = 0;
  for (std::size_t at = r.output.find("sotbench: warning: "); at != std::string::npos; at = r.output.find("sotbench: warning: ", at + 1))
    ++warnings;
  EXPECT_EQ(warnings, 2u) << r.output;
  EXPECT_NE(r.output.find("cue cache"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("track cache"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << r.output;
  expect_reference(out);
}

TEST_F(RunFaults, AReadOnlyFileSystemIsOneErrorBeforeAnyWork) {
  SKIP_WITHOUT_MOUNT();
  const std::string ro = *dir / "read-only";
  const Tmpfs disk(ro, "1m", true);
  ASSERT_TRUE(disk.mounted());
  for (const std::string& args : {"--out " + ro + "/out", "--out " + (*dir / "ro-a") + " --cue-cache " + ro + "/c",
                                  "--out " + (*dir / "ro-b") + " --track-cache " + ro + "/t"}) {
    const auto r = run_command(run(args));
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find("Read-only file system"), std::string::npos) << args << "\n" << r.output;
    EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << "one line: " << r.output;
  }
  EXPECT_FALSE(fs::exists(*dir / "ro-a"));
  const auto merge = run_command(kBin + " merge " + reference + " --out " + ro + "/merged");
  EXPECT_EQ(merge.exit_code, 2) << merge.output;
  EXPECT_NE(merge.output.find("Read-only file system"), std::string::npos) << merge.output;
}

TEST_F(RunFaults, MergeOnAFullDiskLeavesNothing) {
  SKIP_WITHOUT_MOUNT();
  const std::string mount = *dir / "full-merge";
  const Tmpfs disk(mount, "384k");
  ASSERT_TRUE(disk.mounted());
  const auto r = run_command(kBin + " merge " + reference + " --out " + mount + "/merged");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::is_empty(mount)) << "neither --out nor its staging folder stays";
}

// A run killed at a random point (after a random number of finished tracklets and a random few
// milliseconds more), its --resume killed at a later one, then resumed to the end.
TEST_F(RunFaults, RunKilledAtRandomPointsResumesToTheSameBytes) {
  const int total = nlohmann::json::parse(sot::read_file(reference + "/run.json"))["tracklets"].get<int>();
  ASSERT_GT(total, 8);
  std::mt19937 random(2026);
  std::uniform_real_distribution<double> extra(0.0, 0.05);
  int interrupted = 0;
  for (int round = 0; round < 4; ++round) {
    const std::string out = *dir / ("killed-run-" + std::to_string(round));
    const int first = std::uniform_int_distribution<int>(0, total - 8)(random);
    const int second = std::uniform_int_distribution<int>(first + 1, total - 2)(random);
    const std::string at = "killed after " + std::to_string(first) + " and " + std::to_string(second) + " tracklets";
    kill_when(run("--out " + out), parts_at_least(out, first), extra(random));
    interrupted += !fs::exists(out + "/predictions.jsonl");
    kill_when(run("--out " + out + " --resume"), parts_at_least(out, second), extra(random));
    const auto r = run_command(run("--out " + out + " --resume"));
    ASSERT_EQ(r.exit_code, 0) << at << "\n" << r.output;
    SCOPED_TRACE(at);
    expect_reference(out);
  }
  EXPECT_GE(interrupted, 3) << "the kills came after the runs ended: the test tested little";
}

// merge killed at a random point: --out is absent (then a second merge writes it) or whole.
TEST_F(RunFaults, MergeKilledAtRandomPointsLeavesNothingOrTheWholeRun) {
  const std::string a = *dir / "merge-shard0", b = *dir / "merge-shard1", merged = *dir / "merged";
  for (const auto& [folder, shard] : {std::pair{a, "0/2"}, std::pair{b, "1/2"}}) {
    const auto s = run_command(run("--out " + folder + " --shard " + shard));
    ASSERT_EQ(s.exit_code, 0) << s.output;
  }
  const std::string merge = kBin + " merge " + a + " " + b + " --threads 2 --out ";
  ASSERT_EQ(run_command(merge + merged).exit_code, 0);
  std::mt19937 random(2027);
  std::uniform_real_distribution<double> when(0.01, 0.6);
  int interrupted = 0;
  for (int round = 0; round < 4; ++round) {
    const std::string out = *dir / ("killed-merge-" + std::to_string(round));
    const double at = when(random);
    kill_after(merge + out, at);
    SCOPED_TRACE("killed after " + std::to_string(at) + " s");
    if (!fs::exists(out)) {
      ++interrupted;
      const auto r = run_command(merge + out);
      ASSERT_EQ(r.exit_code, 0) << r.output;
    }
    EXPECT_TRUE(same_bytes(out + "/predictions.jsonl", merged + "/predictions.jsonl"));
    EXPECT_TRUE(same_bytes(out + "/run.json", merged + "/run.json"));
    EXPECT_TRUE(report_without_paths(out + "/report/results.csv") == report_without_paths(merged + "/report/results.csv"));
    EXPECT_EQ(leftovers(dir->str()), std::vector<std::string>{}) << "a killed merge's staging folder is removed by the next";
  }
  EXPECT_GE(interrupted, 1) << "the kills came after the merges ended: the test tested little";
}

#if SOTBENCH_HAVE_TORCH
// A training killed at random points, resumed each time, ends with the uninterrupted weights.
TEST_F(RunFaults, TrainKilledAtRandomPointsResumesToTheSameWeights) {
  const auto train_config = [&](const std::string& name) {
    const nlohmann::json j = {{"model", "p2p-lite"},
                              {"out", *dir / name},
                              {"data", {{"dataroot", SOTBENCH_TINY_ROOT}, {"version", "v1.0-synth-tiny"}, {"split", "all"}, {"max_pairs", 64}}},
                              {"points", 32},
                              {"batch", 4},
                              {"max_steps", 40},
                              {"checkpoint_every", 4},
                              {"threads", 1}};
    const std::string path = *dir / (name + ".json");
    spit(path, j.dump());
    return kBin + " train --config " + path;
  };
  // The weights record the config (its out too): every training writes to the same folder name,
  // the uninterrupted one moved aside after.
  const std::string command = train_config("train"), folder = *dir / "train", straight = *dir / "train-straight";
  const auto r0 = run_command(command);
  ASSERT_EQ(r0.exit_code, 0) << r0.output;
  fs::rename(folder, straight);
  std::mt19937 random(2028);
  std::uniform_real_distribution<double> extra(0.0, 0.05);
  // loss.csv is rewritten at every checkpoint: a header and one line per step done.
  const auto steps_at_least = [&](int n) { return "[ $(cat " + folder + "/loss.csv 2>/dev/null | wc -l) -gt " + std::to_string(n) + " ]"; };
  int interrupted = 0;
  for (int round = 0; round < 3; ++round) {
    fs::remove_all(folder);
    const int first = std::uniform_int_distribution<int>(0, 28)(random);
    const int second = std::uniform_int_distribution<int>(first + 1, 36)(random);
    const std::string at = "killed after step " + std::to_string(first) + " and " + std::to_string(second);
    kill_when(command, steps_at_least(first), extra(random));
    interrupted += !fs::exists(folder + "/weights.pt");
    kill_when(command + " --resume", steps_at_least(second), extra(random));
    const auto r = run_command(command + " --resume");
    ASSERT_EQ(r.exit_code, 0) << at << "\n" << r.output;
    SCOPED_TRACE(at);
    for (const char* file : {"weights.pt", "loss.csv", "config.json"})
      EXPECT_TRUE(same_bytes(folder + "/" + file, straight + "/" + file));
    EXPECT_EQ(leftovers(folder), std::vector<std::string>{});
  }
  EXPECT_GE(interrupted, 2) << "the kills came after the trainings ended: the test tested little";
}
#endif

}  // namespace

// Output folders show one run only: an eval rerun with fewer files
// leaves none of the earlier run's files; a generate that is interrupted (SIGTERM, or SIGKILL and
// a later run) leaves the previous dataset complete and no temporary files or staging folders.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <set>

#include "datasets/nuscenes/dataset.hpp"
#include "src/core/atomic_file.hpp"
#include "tests/cli/catalogue.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;
using sot::catalogue::Workspace;
using sot::testing::kBin;

struct Outputs : ::testing::Test {
  const sot::testing::ScratchDir scratch{"outputs"};  // a fresh folder per test, removed after it
  const fs::path dir = scratch.path();

  std::set<std::string> names(const fs::path& folder) const {
    std::set<std::string> out;
    for (const auto& e : fs::directory_iterator(folder)) out.insert(e.path().filename().string());
    return out;
  }
  /// Leftovers of an unfinished write anywhere under dir: `.tmp.<pid>` files, staging folders.
  std::vector<std::string> leftovers() const {
    std::vector<std::string> found;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (name.find(".tmp.") != std::string::npos || name.find(".partial-") != std::string::npos) found.push_back(e.path().string());
    }
    return found;
  }
  /// The dataset at root is one complete run: its tables load and the LIDAR_TOP folder holds
  /// exactly the scans its tables name. Returns the seed of its generation report.
  std::uint64_t complete_dataset_seed(const fs::path& root) const {
    const auto dataset = sot::nuscenes::Dataset::open(root.string(), "v1.0-synth-tiny");
    std::set<std::string> named, present;
    for (const auto& sd : dataset.tables().sample_data)
      if (sd.filename.view().find("/LIDAR_TOP/") != std::string::npos) named.insert(sd.filename.str());
    for (const char* part : {"samples", "sweeps"})
      if (fs::exists(root / part / "LIDAR_TOP"))
        for (const auto& e : fs::directory_iterator(root / part / "LIDAR_TOP"))
          present.insert(std::string(part) + "/LIDAR_TOP/" + e.path().filename().string());
    EXPECT_EQ(named, present);
    return nlohmann::json::parse(sot::read_file((root / "generation_report.json").string()))["seed"].get<std::uint64_t>();
  }
};

TEST_F(Outputs, EvalRerunWithoutPlotsLeavesNoEarlierFile) {
  Workspace w;
  w.dir = dir;
  w.root = fs::path(SOTBENCH_TEST_DATA) / "handmade";
  w.version = "v1.0-handmade";
  const std::string preds = w.gt_predictions("gt.jsonl");
  const std::string eval = kBin + " eval --dataroot " + w.root.string() + " --version v1.0-handmade --split all --categories all --tracker GT --predictions " + preds +
                           " --out " + (dir / "out").string();
  ASSERT_EQ(sot::testing::run_command(eval).exit_code, 0);
  EXPECT_TRUE(names(dir / "out").count("success_Mean.png"));
  const auto r = sot::testing::run_command(eval + " --no-plots");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(names(dir / "out"), (std::set<std::string>{"drift.csv", "report.md", "results.csv", "results.json", "tables.tex", "tracklets.csv"}));
  EXPECT_TRUE(leftovers().empty());
}

TEST_F(Outputs, GenerateInterruptedKeepsThePreviousDatasetWhole) {
  const fs::path out = dir / "g";
  const std::string generate = kBin + " generate --preset tiny --no-images --out " + out.string();
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(sot::testing::run_command(generate + " --seed 0").exit_code, 0);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // SIGTERM at several moments of a replacing run: the folder holds seed 0 or seed 7, whole.
  for (const double share : {0.1, 0.5, 0.9}) {
    const auto r = sot::testing::run_command("(" + generate + " --replace --seed 7 >/dev/null & pid=$!; sleep " +
                                             std::to_string(share * seconds) + "; kill -TERM $pid; wait $pid; echo rc=$?)");
    const std::uint64_t seed = complete_dataset_seed(out);
    EXPECT_TRUE(seed == 0 || seed == 7) << seed;
    EXPECT_TRUE(leftovers().empty()) << leftovers().front() << "\n" << r.output;
  }
  // SIGKILL cannot be caught: the staging folder stays beside the target until the next run.
  sot::testing::run_command("(" + generate + " --replace --seed 7 >/dev/null & pid=$!; sleep " + std::to_string(0.5 * seconds) +
                            "; kill -KILL $pid; wait $pid)");
  const std::uint64_t seed = complete_dataset_seed(out);
  EXPECT_TRUE(seed == 0 || seed == 7) << seed;
  ASSERT_EQ(sot::testing::run_command(generate + " --replace --seed 3").exit_code, 0);
  EXPECT_EQ(complete_dataset_seed(out), 3u);
  EXPECT_TRUE(leftovers().empty()) << leftovers().front();
}

}  // namespace

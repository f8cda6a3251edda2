// Every shipped experiment config (configs/experiments/, recursively) reads without error, names
// registered trackers, reads back unchanged from the config as run, and (configs with a report
// block) names paper rows that the chosen paper table has. The learned trackers of the paper
// configs use the weights of their input: raw frames -> results/weights/NAME/, frames with cues ->
// results/weights/NAME-cues/.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/paper_reference.hpp"
#include "src/core/error.hpp"
#include "src/core/params.hpp"
#include "src/runner/experiment_config.hpp"
#include "src/trackers/registry.hpp"

namespace {

namespace fs = std::filesystem;

// Whether the config names p2p-lite or m2track-lite (registered only in builds with libtorch).
bool names_learned(const fs::path& file) {
  for (const auto& t : sot::params::load(file.string()).value("trackers", nlohmann::json::array())) {
    const std::string name = t.value("name", "");
    if (name == "p2p-lite" || name == "m2track-lite") return true;
  }
  return false;
}

// Reads a config, or (build without libtorch, config naming a learned tracker) checks that the
// error names the learned tracker and returns nullopt.
std::optional<sot::runner::ExperimentConfig> read_config(const fs::path& file) {
  if (!SOTBENCH_HAVE_TORCH && names_learned(file)) {
    try {
      sot::runner::read_experiment_config(sot::params::load(file.string()), file.string());
      ADD_FAILURE() << "a learned tracker is read in a build without libtorch";
    } catch (const sot::InputError& e) {
      const std::string what = e.what();
      EXPECT_TRUE(what.find("\"p2p-lite\"") != std::string::npos || what.find("\"m2track-lite\"") != std::string::npos) << what;
    }
    return std::nullopt;
  }
  return sot::runner::read_experiment_config(sot::params::load(file.string()), file.string());
}

std::vector<fs::path> experiment_configs() {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(SOTBENCH_CONFIGS) / "experiments"))
    if (e.is_regular_file() && e.path().extension() == ".json") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

struct ShippedConfigs : ::testing::Test {
  void SetUp() override { sot::trackers::register_builtin_trackers(); }
};

TEST_F(ShippedConfigs, EveryConfigReadsAndNamesRegisteredTrackers) {
  const auto files = experiment_configs();
  ASSERT_GE(files.size(), 12u);  // 3 at the top, 9 in paper/
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    std::optional<sot::runner::ExperimentConfig> read;
    ASSERT_NO_THROW(read = read_config(file));
    if (!read) continue;
    const sot::runner::ExperimentConfig& c = *read;
    ASSERT_FALSE(c.trackers.empty());
    for (const auto& t : c.trackers) EXPECT_NE(sot::trackers::registry().find(t.name), nullptr) << t.name;
    EXPECT_GT(c.run_count(), 0u);
    // The config as run reads back to the same config.
    const nlohmann::json as_run = sot::runner::to_json(c);
    EXPECT_EQ(sot::runner::to_json(sot::runner::read_experiment_config(as_run, "as-run")), as_run);
    // Paper names name rows of the chosen paper table.
    const auto table = sot::eval::parse_paper_main_table(c.report.paper_table);
    ASSERT_TRUE(table.has_value()) << c.report.paper_table;
    for (const auto& [run, row] : c.report.paper_names)
      EXPECT_NE(sot::eval::find_paper_row_named(sot::eval::paper_rows(sot::eval::paper_tables(), *table), row), nullptr)
          << run << " -> " << row;
  }
}

TEST_F(ShippedConfigs, PaperConfigsCarryFloorsPaperReferenceAndTheWeightsOfTheirInput) {
  int paper = 0;
  for (const fs::path& file : experiment_configs()) {
    if (file.parent_path().filename() != "paper") continue;
    ++paper;
    SCOPED_TRACE(file.string());
    const auto read = read_config(file);
    if (!read) continue;
    const sot::runner::ExperimentConfig& c = *read;
    EXPECT_TRUE(c.report.floors);
    EXPECT_TRUE(c.report.paper);
    EXPECT_FALSE(c.report.title.empty());
    EXPECT_EQ(c.output, "runs/paper/" + file.stem().string());
    EXPECT_EQ(c.dataroot, "data/synth-mini-seed0");
    EXPECT_EQ(c.split, "val");
    for (const auto& t : c.trackers) {
      if (t.name != "p2p-lite" && t.name != "m2track-lite") continue;
      ASSERT_FALSE(t.runs_with_labels.empty()) << t.label << ": a learned tracker runs only with the variants its weights fit";
      bool cues = false, raw = false;
      for (const auto& v : c.variants)
        if (t.runs_with(v.label)) (v.cues ? cues : raw) = true;
      EXPECT_FALSE(cues && raw) << t.label << " runs with and without cues on one weights file";
      EXPECT_EQ(t.params.at("weights"), "results/weights/" + t.name + (cues ? "-cues" : "") + "/weights.pt") << t.label;
    }
  }
  EXPECT_EQ(paper, 9);
}

}  // namespace

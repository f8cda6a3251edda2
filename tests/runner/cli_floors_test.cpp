// `sotbench run` with the report block on the generated tiny dataset: the floor row "first box
// kept" scores exactly what `kalman` (prior speed 0, protocol mode) scores, because in that mode
// kalman's reference is its own result and its box never moves; a tracker's `runs_with` limits
// the runs; the report carries the config's title and the floor rows.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "src/core/atomic_file.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

using sot::testing::run_command;

// The main table's row with this label in results.json: category -> (success, precision).
std::map<std::string, std::pair<double, double>> main_row(const nlohmann::json& results, const std::string& label) {
  std::map<std::string, std::pair<double, double>> out;
  for (const auto& t : results.at("tables")) {
    if (t.at("id") != "main") continue;
    for (const auto& row : t.at("rows")) {
      if (row.at("label") != label) continue;
      for (const auto& [cat, cell] : row.at("cells").items())
        if (!cell.at("success").is_null()) out[cat] = {cell.at("success").get<double>(), cell.at("precision").get<double>()};
    }
  }
  return out;
}

TEST(CliFloors, FirstBoxFloorEqualsKalmanWithoutMotionAndVariantsLimitTheRuns) {
  sot::testing::ScratchDir dir("cli-floors");
  nlohmann::json j = nlohmann::json::parse(R"({
    "dataset": {"version": "v1.0-synth-tiny"}, "split": "all", "categories": ["all"],
    "trackers": [{"name": "kalman", "runs_with": ["cues-off"]},
                 {"name": "kalman", "label": "kalman-moving", "params": {"prior_speed_mps": 1.0}, "runs_with": ["also-off"]}],
    "variants": [{"label": "cues-off", "cues": false}, {"label": "also-off", "cues": false}],
    "report": {"title": "Floors on tiny", "floors": true}})");
  j["dataset"]["dataroot"] = SOTBENCH_TINY_ROOT;
  const std::string config = dir / "e.json", out = dir / "out";
  std::ofstream(config) << j.dump();
  const auto r = run_command(std::string(SOTBENCH_BINARY) + " run --config " + config + " --out " + out + " --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("2 run(s) (2 tracker(s), 2 variant(s))"), std::string::npos) << r.output;

  // Only the two runs of the config were made.
  std::set<std::pair<std::string, std::string>> runs;
  std::istringstream lines(sot::read_file(out + "/predictions.jsonl"));
  for (std::string line; std::getline(lines, line);) {
    const auto rec = nlohmann::json::parse(line);
    runs.insert({rec.at("tracker").get<std::string>(), rec.at("variant").get<std::string>()});
  }
  EXPECT_EQ(runs, (std::set<std::pair<std::string, std::string>>{{"kalman", "cues-off"}, {"kalman-moving", "also-off"}}));

  const auto results = nlohmann::json::parse(sot::read_file(out + "/report/results.json"));
  const auto kalman = main_row(results, "kalman [cues-off]");
  const auto floor = main_row(results, "floor: first box kept");
  const auto oracle = main_row(results, "oracle: constant velocity of GT boxes 0 and 1");
  ASSERT_GE(kalman.size(), 3u);  // the tiny preset's categories, and the Mean
  EXPECT_EQ(kalman, floor);
  EXPECT_NE(main_row(results, "kalman-moving [also-off]"), floor);  // the prior speed moves the box
  EXPECT_NE(oracle, floor);
  EXPECT_EQ(results.at("config").at("floors"), true);

  const std::string md = sot::read_file(out + "/report/report.md");
  EXPECT_EQ(md.rfind("# Floors on tiny\n", 0), 0u);
  EXPECT_NE(md.find("| *floor: first box kept* |"), std::string::npos);
  EXPECT_NE(md.find("| *oracle: constant velocity of GT boxes 0 and 1* |"), std::string::npos);
}

}  // namespace

// `sotbench config-defaults`: the defaults printed read back to the same preset (through
// `generate --preset-file`, which checks the file before writing anything), and --describe
// gives units and bounds.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "datasets/synth/config.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

using sot::testing::kBin;

TEST(CliConfigDefaults, PrintedDefaultsReadBackToTheDefaults) {
  const auto r = sot::testing::run_command(kBin + " config-defaults generator");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json printed = nlohmann::json::parse(r.output);
  EXPECT_EQ(sot::synth::config_from_json(printed, "printed"), sot::synth::GeneratorConfig{});
  EXPECT_EQ(printed.at("world").at("lane_width_m"), 3.4);
}

TEST(CliConfigDefaults, DescribeGivesUnitsAndBounds) {
  const auto r = sot::testing::run_command(kBin + " config-defaults generator --describe");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json d = nlohmann::json::parse(r.output);
  EXPECT_EQ(d.at("world").at("lane_width_m").at("unit"), "m");
  EXPECT_EQ(d.at("world").at("lane_width_m").at("allowed"), "> 0");
  EXPECT_EQ(d.at("segmentor").at("miss_base").at("allowed"), "0..1");
  EXPECT_EQ(d.at("preset").at("required"), true);
}

TEST(CliConfigDefaults, UnknownComponentAndBadPresetFileExitTwo) {
  auto r = sot::testing::run_command(kBin + " config-defaults tracker");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown component 'tracker' (known: generator)"), std::string::npos) << r.output;
  const sot::testing::ScratchDir scratch("cli-config");
  const std::filesystem::path dir = scratch.path();
  const std::string preset = (dir / "p.json").string();
  std::ofstream(preset) << "{\"preset\": \"x\",\n \"world\": {\"lane_widht_m\": 3}}";
  r = sot::testing::run_command(kBin + " generate --preset-file " + preset + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(preset + ": world.lane_widht_m: unknown key 'lane_widht_m' (did you mean 'lane_width_m'?)"), std::string::npos)
      << r.output;
  std::ofstream(preset) << "{\"preset\": \"x\",\n \"world\": {\"lane_width_m\": 1e999}}";
  r = sot::testing::run_command(kBin + " generate --preset-file " + preset + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(preset + ": line 2, column 32: number 1e999 is outside the range of a double"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

}  // namespace

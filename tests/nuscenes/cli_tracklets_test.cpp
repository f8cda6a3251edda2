// `sotbench tracklets` end to end: the fingerprint on the hand-written dataset, and one clear error
// line with exit code 2 for broken input.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "tests/support/run_command.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;
using sot::testing::kBin;
const std::string kRoot = std::string(SOTBENCH_TEST_DATA) + "/handmade";

TEST(CliTracklets, PrintsTheFingerprintAndWritesJson) {
  const sot::testing::ScratchDir scratch("fp");
  const std::string json = scratch / "fp.json";
  const auto r = sot::testing::run_command(kBin + " tracklets --dataroot " + kRoot + " --version v1.0-handmade --split val --json " + json);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("Car                   2          6"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Total                 6         15"), std::string::npos) << r.output;
  std::ifstream in(json);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"frames\": 15"), std::string::npos) << text;
}

TEST(CliTracklets, HelpListsTheSubcommands) {
  const auto r = sot::testing::run_command(kBin + " --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("tracklets"), std::string::npos) << r.output;
}

TEST(CliTracklets, UnknownSplitIsOneErrorLine) {
  const auto r = sot::testing::run_command(kBin + " tracklets --dataroot " + kRoot + " --version v1.0-handmade --split vall");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("sotbench: error: --split: unknown split \"vall\" (known: all, custom, "), std::string::npos) << r.output;
}

TEST(CliTracklets, DanglingTokenNamesTableTokenAndField) {
  const sot::testing::ScratchDir scratch("dangling");
  const fs::path root = scratch.path();
  fs::copy(kRoot, root, fs::copy_options::recursive);
  // Point the first annotation of car1 at an instance that does not exist.
  const fs::path ann = root / "v1.0-handmade" / "sample_annotation.json";
  std::ifstream in(ann);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  const std::string needle = "\"instance_token\": \"";
  const auto p = text.find(needle);
  ASSERT_NE(p, std::string::npos);
  text.replace(p + needle.size(), 32, std::string(31, 'a') + "b");
  std::ofstream(ann) << text;
  const auto r = sot::testing::run_command(kBin + " tracklets --dataroot " + root.string() + " --version v1.0-handmade");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("sample_annotation.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("instance_token"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(std::string(31, 'a') + "b"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

}  // namespace

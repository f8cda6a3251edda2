// `sotbench cues` on the generated tiny dataset: the JSON summary's totals and per-annotation
// counts, identical summaries on 1 and 2 threads, and bad options as one error line with exit 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/core/atomic_file.hpp"
#include "tests/cues/mask_export.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/tiny_keyframes.hpp"

namespace {

const std::string kCues = std::string(SOTBENCH_BINARY) + " cues --dataroot " + SOTBENCH_TINY_ROOT +
                          " --version v1.0-synth-tiny --split all";

TEST(CliCues, JsonSummaryHasTotalsAndPerAnnotationCounts) {
  sot::testing::ScratchDir dir("cli-cues");
  const std::string one = dir.str() + "/one.json", two = dir.str() + "/two.json";
  const auto r1 = sot::testing::run_command(kCues + " --threads 1 --json " + one);
  ASSERT_EQ(r1.exit_code, 0) << r1.output;
  EXPECT_NE(r1.output.find("cues inside 1.2x a box"), std::string::npos) << r1.output;
  const auto r2 = sot::testing::run_command(kCues + " --threads 2 --json " + two);
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  EXPECT_EQ(sot::read_file(one), sot::read_file(two));

  const auto j = nlohmann::json::parse(sot::read_file(one));
  EXPECT_EQ(j["keyframes"].get<int>(), 20);
  EXPECT_GT(j["masks_with_lidar"].get<int>(), 0);
  EXPECT_LE(j["masks_with_lidar"].get<int>(), j["masks"].get<int>());
  EXPECT_EQ(j["cues"].get<int>(), 120 * j["masks_with_lidar"].get<int>());  // strategy 3, lambda 120
  long raw = 0, with_cues = 0;
  for (const auto& a : j["annotations"]) {
    EXPECT_EQ(a["token"].get<std::string>().size(), 32u);
    EXPECT_EQ(a["num_lidar_pts"].get<int>(), a["num_lidar_pts_file"].get<int>()) << a.dump();
    EXPECT_GE(a["num_points_with_cues"].get<int>(), a["num_lidar_pts"].get<int>());
    raw += a["num_lidar_pts"].get<int>();
    with_cues += a["num_points_with_cues"].get<int>();
  }
  EXPECT_GT(j["annotations"].size(), 100u);
  // The Fig. 1 bins per category count every annotation once, raw and with cues.
  std::size_t in_categories = 0;
  for (const auto& [name, c] : j["categories"].items()) {
    const auto n = c["annotations"].get<std::size_t>();
    in_categories += n;
    EXPECT_EQ(c["raw"][0].get<std::size_t>() + c["raw"][1].get<std::size_t>() + c["raw"][2].get<std::size_t>(), n) << name;
    EXPECT_EQ(c["raw_plus_cues"][0].get<std::size_t>() + c["raw_plus_cues"][1].get<std::size_t>() + c["raw_plus_cues"][2].get<std::size_t>(), n) << name;
    EXPECT_LE(c["raw_plus_cues"][0].get<std::size_t>(), c["raw"][0].get<std::size_t>()) << name;
  }
  EXPECT_EQ(in_categories, j["annotations"].size());
  EXPECT_TRUE(j["categories"].contains("Car"));
  EXPECT_GT(with_cues, raw);

  // Strategy 1 gives more cues than lambda per mask (near masks get up to 2 lambda).
  const auto r3 = sot::testing::run_command(kCues + " --strategy 1 --json " + one);
  ASSERT_EQ(r3.exit_code, 0) << r3.output;
  const auto k = nlohmann::json::parse(sot::read_file(one));
  EXPECT_GT(k["cues"].get<int>(), 120 * k["masks_with_lidar"].get<int>());
  EXPECT_LE(k["cues"].get<int>(), 240 * k["masks_with_lidar"].get<int>());
}

TEST(CliCues, BadOptionsAreOneErrorLineWithExitTwo) {
  sot::testing::ScratchDir dir("cli-cues-bad");
  auto r = sot::testing::run_command(kCues + " --resolution 800by450");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--resolution"), std::string::npos) << r.output;
  r = sot::testing::run_command(kCues + " --association closest");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("association"), std::string::npos) << r.output;
  const std::string config = dir.str() + "/cues.json";
  std::ofstream(config) << "{\"lamda\": 50}\n";
  r = sot::testing::run_command(kCues + " --config " + config);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("lamda"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(config), std::string::npos) << r.output;
}

// A copy of tiny's tables, scans and masks (no images: cues never read them) with one mask file
// replaced by another camera's, then removed.
TEST(CliCues, WrongOrMissingMaskFileIsOneErrorLine) {
  namespace fs = std::filesystem;
  sot::testing::ScratchDir dir("cli-cues-masks");
  const fs::path src(SOTBENCH_TINY_ROOT), dst(dir.str());
  for (const char* sub : {"v1.0-synth-tiny", "samples/LIDAR_TOP", "masks"}) {
    fs::create_directories(dst / sub);
    fs::copy(src / sub, dst / sub, fs::copy_options::recursive);
  }
  std::vector<fs::path> front;
  for (const auto& e : fs::directory_iterator(dst / "masks/CAM_FRONT")) front.push_back(e.path());
  std::sort(front.begin(), front.end());
  ASSERT_GE(front.size(), 2u);
  const std::string cues = std::string(SOTBENCH_BINARY) + " cues --dataroot " + dir.str() + " --version v1.0-synth-tiny --split all";
  ASSERT_EQ(sot::testing::run_command(cues).exit_code, 0);
  fs::copy_file(front[1], front[0], fs::copy_options::overwrite_existing);
  auto r = sot::testing::run_command(cues);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(front[0].string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the mask file is for sample_data"), std::string::npos) << r.output;
  fs::remove(front[0]);
  r = sot::testing::run_command(cues);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(front[0].string()), std::string::npos) << r.output;
}

// The cue cache: a cold run stores every keyframe, a warm run reads them all, and both give the
// summary of a run without cache, byte for byte. The tiny mask files as a COCO results file
// (--masks coco:FILE) give that summary too (but for the source's name).
TEST(CliCues, CacheAndCocoSourceGiveTheSameSummary) {
  sot::testing::ScratchDir dir("cli-cues-cache");
  const std::string plain = dir.str() + "/plain.json", cold = dir.str() + "/cold.json", warm = dir.str() + "/warm.json";
  const std::string cache = " --cache " + dir.str() + "/cache";
  auto r = sot::testing::run_command(kCues + " --json " + plain);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = sot::testing::run_command(kCues + cache + " --json " + cold);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("0 keyframes read, 20 generated"), std::string::npos) << r.output;
  r = sot::testing::run_command(kCues + cache + " --threads 2 --json " + warm);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("20 keyframes read, 0 generated"), std::string::npos) << r.output;
  EXPECT_EQ(sot::read_file(plain), sot::read_file(cold));
  EXPECT_EQ(sot::read_file(plain), sot::read_file(warm));
  r = sot::testing::run_command(kCues + cache + " --lambda 60 --json " + warm);  // another configuration: new entries
  EXPECT_NE(r.output.find("0 keyframes read, 20 generated"), std::string::npos) << r.output;

  // Another program (here the same one with a byte appended, which an ELF loader ignores) never
  // reads the entries: a rebuild may generate different cues.
  const std::string other = dir.str() + "/sotbench-rebuilt";
  std::filesystem::copy_file(SOTBENCH_BINARY, other);
  { std::ofstream(other, std::ios::app | std::ios::binary) << '\n'; }
  std::filesystem::permissions(other, std::filesystem::perms::owner_all);
  const std::string other_cues = other + kCues.substr(std::string(SOTBENCH_BINARY).size());
  r = sot::testing::run_command(other_cues + cache + " --json " + warm);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("0 keyframes read, 20 generated"), std::string::npos) << r.output;
  EXPECT_EQ(sot::read_file(plain), sot::read_file(warm));

  const auto& tiny = sot::testing::tiny_keyframes();
  const std::string coco = dir.str() + "/results.json";
  sot::write_file_atomically(coco, sot::testing::coco_dict_of(tiny.frames, tiny.mask_files).dump());
  const std::string from_coco = dir.str() + "/coco.json";
  r = sot::testing::run_command(kCues + " --masks coco:" + coco + " --json " + from_coco);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto a = nlohmann::json::parse(sot::read_file(plain)), b = nlohmann::json::parse(sot::read_file(from_coco));
  EXPECT_EQ(b["masks_source"], "coco:" + coco);
  b["masks_source"] = a["masks_source"];
  EXPECT_EQ(a, b);
  EXPECT_GT(a["cues"].get<int>(), 1000);
}

}  // namespace

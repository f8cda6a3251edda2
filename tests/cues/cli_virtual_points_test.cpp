// `sotbench cues` and `sotbench run` with virtual points read from files, end to end on the tiny
// dataset: the files sotbench's export writes give the generated cues' totals and, tracked by the
// shipped point trackers, the generated run's records bit for bit; a scan without a file is an
// error, or no cues counted in the report.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "src/contracts/protocol.hpp"
#include "src/core/atomic_file.hpp"
#include "src/cues/mvp_export.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/tiny_keyframes.hpp"

namespace {

using namespace sot;
namespace fs = std::filesystem;

const std::string kTiny = std::string(" --dataroot ") + SOTBENCH_TINY_ROOT + " --version v1.0-synth-tiny";

// The export of every tiny keyframe's generated cues (default configuration, mask files) into `dir`.
void export_all(const fs::path& dir, std::size_t skip_every = 0) {
  const auto& t = sot::testing::tiny_keyframes();
  for (std::size_t i = 0; i < t.frames.size(); ++i) {
    if (skip_every > 0 && i % skip_every == 0) continue;
    const cues::CueSet set = cues::generate_cues(t.frames[i], t.mask_files[i], cues::CueConfig{});
    write_file_atomically((dir / (fs::path(t.frames[i].lidar_path).filename().string() + ".pkl.npy")).string(),
                          cues::mvp_npy_bytes(t.frames[i], set, contracts::protocol_names().segmentor_classes));
  }
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// Each record's box and point count by (tracker, variant, tracklet, sample).
std::map<std::string, std::string> boxes_by_variant(const fs::path& predictions, const std::string& variant) {
  std::map<std::string, std::string> out;
  std::ifstream in(predictions);
  for (std::string line; std::getline(in, line);) {
    const nlohmann::json r = nlohmann::json::parse(line);
    if (r.at("variant") != variant) continue;
    const std::string key = r.at("tracker").get<std::string>() + " " + r.at("tracklet_token").get<std::string>() + " " +
                            r.at("sample_token").get<std::string>();
    out[key] = r.at("translation").dump() + r.at("size").dump() + r.at("rotation").dump() + r.at("num_points_with_cues").dump();
  }
  return out;
}

TEST(CliVirtualPoints, ExportedFilesGiveTheGeneratedTotals) {
  sot::testing::ScratchDir dir("cli-vp-totals");
  export_all(dir.path());
  const std::string cues = std::string(SOTBENCH_BINARY) + " cues" + kTiny + " --split all --json ";
  const auto generated = sot::testing::run_command(cues + (dir.path() / "gen.json").string());
  ASSERT_EQ(generated.exit_code, 0) << generated.output;
  const auto read = sot::testing::run_command(cues + (dir.path() / "read.json").string() + " --virtual-points mvp:" + dir.path().string());
  ASSERT_EQ(read.exit_code, 0) << read.output;
  EXPECT_NE(read.output.find("0 keyframes without a file"), std::string::npos) << read.output;
  const nlohmann::json g = read_json(dir.path() / "gen.json"), r = read_json(dir.path() / "read.json");
  EXPECT_EQ(r.at("virtual_points"), "mvp:" + dir.path().string());
  EXPECT_GT(g.at("cues").get<long>(), 1000);
  EXPECT_EQ(r.at("cues"), g.at("cues"));
  EXPECT_EQ(r.at("cues_inside_box_1_2"), g.at("cues_inside_box_1_2"));
  EXPECT_EQ(r.at("categories"), g.at("categories"));
  EXPECT_EQ(r.at("annotations"), g.at("annotations"));
}

TEST(CliVirtualPoints, ARunOnExportedFilesGivesTheGeneratedRunsRecords) {
  sot::testing::ScratchDir dir("cli-vp-run");
  const fs::path files = dir.path() / "vp";
  fs::create_directories(files);
  export_all(files);
  const nlohmann::json config = {
      {"dataset", {{"dataroot", SOTBENCH_TINY_ROOT}, {"version", "v1.0-synth-tiny"}}},
      {"split", "all"},
      {"trackers", {{{"name", "p2p-style"}}, {{"name", "m2track-style"}}}},
      {"variants", {{{"label", "generated"}, {"cues", true}}, {{"label", "files"}, {"cues", true}, {"virtual_points", "mvp:" + files.string()}}}}};
  sot::testing::spit((dir.path() / "e.json").string(), config.dump());
  const auto r = sot::testing::run_command(std::string(SOTBENCH_BINARY) + " run --config " + (dir.path() / "e.json").string() +
                                           " --out " + (dir.path() / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("virtual_points=mvp:" + files.string()), std::string::npos) << "the run's vars say where the cues came from";
  EXPECT_NE(r.output.find("virtual_points=generated"), std::string::npos);
  const auto generated = boxes_by_variant(dir.path() / "out" / "predictions.jsonl", "generated");
  const auto read = boxes_by_variant(dir.path() / "out" / "predictions.jsonl", "files");
  ASSERT_GT(generated.size(), 100u);
  EXPECT_EQ(read, generated) << "every box and point count of the run on files is the generated run's";
}

TEST(CliVirtualPoints, AScanWithoutAFileIsAnErrorOrNoCuesCountedInTheReport) {
  sot::testing::ScratchDir dir("cli-vp-missing");
  const fs::path files = dir.path() / "vp";
  fs::create_directories(files);
  export_all(files, 4);  // every fourth keyframe has no file
  const std::string cues = std::string(SOTBENCH_BINARY) + " cues" + kTiny + " --split all --virtual-points mvp:" + files.string();
  const auto error = sot::testing::run_command(cues);
  EXPECT_EQ(error.exit_code, 2) << error.output;
  EXPECT_NE(error.output.find("no virtual-point file for this scan"), std::string::npos) << error.output;
  const auto none = sot::testing::run_command(cues + " --virtual-points-missing none");
  ASSERT_EQ(none.exit_code, 0) << none.output;
  const std::size_t keyframes = sot::testing::tiny_keyframes().frames.size();
  EXPECT_NE(none.output.find(std::to_string((keyframes + 3) / 4) + " keyframes without a file"), std::string::npos) << none.output;

  const nlohmann::json config = {
      {"dataset", {{"dataroot", SOTBENCH_TINY_ROOT}, {"version", "v1.0-synth-tiny"}}},
      {"split", "all"},
      {"trackers", {{{"name", "p2p-style"}}}},
      {"variants", {{{"label", "files"}, {"cues", true}, {"virtual_points", "mvp:" + files.string()}, {"virtual_points_missing", "none"}}}}};
  sot::testing::spit((dir.path() / "e.json").string(), config.dump());
  const auto run = sot::testing::run_command(std::string(SOTBENCH_BINARY) + " run --config " + (dir.path() / "e.json").string() +
                                             " --out " + (dir.path() / "out").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json results = read_json(dir.path() / "out" / "report" / "results.json");
  bool noted = false;
  for (const auto& note : results.at("notes"))
    noted |= note.get<std::string>().find("variant files: ") == 0 && note.get<std::string>().find("had no virtual-point file") != std::string::npos;
  EXPECT_TRUE(noted) << results.at("notes").dump();
}

}  // namespace

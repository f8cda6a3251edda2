// `sotbench eval` end to end on the hand-written dataset (tests/data/handmade): predictions = GT
// score 100.00 / 100.00; bad predictions files fail with exit code 2 and one line naming the line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "datasets/nuscenes/tracklets.hpp"
#include "src/contracts/records.hpp"
#include "src/core/atomic_file.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;
using sot::testing::kBin;
const std::string kRoot = std::string(SOTBENCH_TEST_DATA) + "/handmade";

struct CliEval : ::testing::Test {
  sot::testing::ScratchDir scratch{"cli-eval"};
  fs::path dir = scratch.path();
  std::vector<std::string> lines;  // predictions = GT, one JSON line per frame
  std::vector<std::string> first_tracklet_samples;
  std::string first_tracklet;

  void SetUp() override {
    const auto dataset = sot::nuscenes::Dataset::open(kRoot, "v1.0-handmade");
    const auto set = sot::nuscenes::build_tracklets(dataset, {"val", {}}, {"Car", "Pedestrian", "Truck", "Trailer", "Bus"});
    for (const auto& t : set.tracklets)
      for (const auto& f : t.frames)
        lines.push_back(sot::contracts::format_record_jsonl({{"GT", ""}, {{"cues", "off"}}, t.instance_token, f.sample_token, f.gt_box}));
    first_tracklet = set.tracklets.front().instance_token.str();
  }

  std::string write(const std::string& name, const std::vector<std::string>& ls) {
    std::string text;
    for (const auto& l : ls) text += l + "\n";
    const std::string path = (dir / name).string();
    sot::write_file_atomically(path, text);
    return path;
  }
  sot::testing::CommandResult eval(const std::string& args) {
    return sot::testing::run_command(kBin + " eval --dataroot " + kRoot + " --version v1.0-handmade --split val --out " +
                                     (dir / "out").string() + " " + args);
  }
};

TEST_F(CliEval, GroundTruthScores100AndWritesEveryReport) {
  const auto r = eval("--predictions " + write("gt.jsonl", lines) + " --paper");
  // Trailer and Bus have no frames here: the paper's Mean (over five categories) is not shown.
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("GT: Car 100.00 / 100.00 Pedestrian 100.00 / 100.00 Truck 100.00 / 100.00 Trailer - / - Bus - / - "
                          "| Mean 100.00 / 100.00"),
            std::string::npos)
      << r.output;
  for (const char* f : {"report.md", "tables.tex", "results.csv", "tracklets.csv", "results.json", "success_Mean.png",
                        "precision_Car.png"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  const std::string md = sot::read_file((dir / "out" / "report.md").string());
  EXPECT_NE(md.find("- Dataset: nuScenes v1.0-handmade"), std::string::npos) << md;
  EXPECT_NE(md.find("Car 2 / 6; Pedestrian 2 / 4; Truck 1 / 2; Trailer 0 / 0; Bus 0 / 0; total 5 / 12"), std::string::npos) << md;
  EXPECT_NE(md.find("| Tracker | Car [6] | Pedestrian [4] | Truck [2] | Trailer [0] | Bus [0] | Mean [12] |"), std::string::npos);
  EXPECT_NE(md.find("| GT | 100.00 / 100.00 | 100.00 / 100.00 | 100.00 / 100.00 | - / - | - / - | 100.00 / 100.00 |"),
            std::string::npos) << md;
  EXPECT_NE(md.find("By experiment variable 'cues'"), std::string::npos);
  EXPECT_NE(md.find("- Tracklet rule: first annotation"), std::string::npos) << md;
}

// The per-tracklet scores are tracklets.csv's rows; results.json repeats them only when asked.
TEST_F(CliEval, JsonTrackletsOnlyWithTheOption) {
  const std::string predictions = write("gt.jsonl", lines);
  auto r = eval("--predictions " + predictions + " --no-plots");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto plain = nlohmann::json::parse(sot::read_file((dir / "out" / "results.json").string()));
  EXPECT_FALSE(plain.contains("tracklets"));
  std::size_t csv_rows = 0;
  std::istringstream csv(sot::read_file((dir / "out" / "tracklets.csv").string()));
  for (std::string line; std::getline(csv, line);)
    if (!line.empty() && line[0] != '#' && line.rfind("tracker,", 0) != 0) ++csv_rows;
  EXPECT_EQ(csv_rows, 5u);  // one run x 5 tracklets
  r = eval("--predictions " + predictions + " --no-plots --json-tracklets");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto with = nlohmann::json::parse(sot::read_file((dir / "out" / "results.json").string()));
  ASSERT_TRUE(with.contains("tracklets"));
  EXPECT_EQ(with["tracklets"].size(), csv_rows);
  EXPECT_EQ(with["tables"], plain["tables"]);
}

TEST_F(CliEval, CsvPredictionsAndFirstFramesOptional) {
  // Same boxes as CSV, without a record for the first frames (the protocol gives them).
  std::string csv = "tracker,tracklet_token,sample_token,x,y,z,w,l,h,qw,qx,qy,qz\n";
  const auto dataset = sot::nuscenes::Dataset::open(kRoot, "v1.0-handmade");
  const auto set = sot::nuscenes::build_tracklets(dataset, {"val", {}}, {"Car", "Pedestrian", "Truck", "Trailer", "Bus"});
  for (const auto& t : set.tracklets)
    for (std::size_t i = 1; i < t.frames.size(); ++i) {
      const auto& b = t.frames[i].gt_box;
      const auto q = sot::to_wxyz(b.orientation);
      char buf[512];
      std::snprintf(buf, sizeof buf, "csvgt,%s,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                    t.instance_token.str().c_str(), t.frames[i].sample_token.str().c_str(), b.center.x(), b.center.y(),
                    b.center.z(), b.wlh.x(), b.wlh.y(), b.wlh.z(), q[0], q[1], q[2], q[3]);
      csv += buf;
    }
  sot::write_file_atomically((dir / "p.csv").string(), csv);
  const auto r = eval("--predictions " + (dir / "p.csv").string() + " --no-plots");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("csvgt: Car 100.00 / 100.00"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("| Mean 100.00 / 100.00"), std::string::npos) << r.output;
}

TEST_F(CliEval, MissingFrameIsAnErrorUnlessAllowed) {
  auto ls = lines;
  ls.erase(ls.begin() + 1);  // the first tracklet's second frame
  const std::string p = write("missing.jsonl", ls);
  auto r = eval("--predictions " + p);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("sotbench: error: " + p + ": GT: 1 frame(s) missing, the first: tracklet " + first_tracklet + " frame 1"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(") (use --allow-missing to count them as overlap 0 / error infinity)"), std::string::npos)
      << "the command names its own option: " << r.output;
  r = eval("--predictions " + p + " --allow-missing --no-plots");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("note: GT: 1 missing frame(s) counted as overlap 0 / error infinity (--allow-missing)"), std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("Car 100.00 / 100.00"), std::string::npos) << r.output;
}

TEST_F(CliEval, BadLinesAreOneErrorLineNamingTheLine) {
  auto dup = lines;
  dup.push_back(lines[2]);
  auto r = eval("--predictions " + write("dup.jsonl", dup));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("dup.jsonl: line " + std::to_string(dup.size()) + ": duplicate frame for GT: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("is also on line 3"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;

  auto unknown = lines;
  unknown[3].replace(unknown[3].find("\"tracklet_token\":\"") + 18, 32, std::string(32, 'e'));
  r = eval("--predictions " + write("unknown.jsonl", unknown));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown.jsonl: line 4: unknown tracklet token eeeeeeeeeeeeeeeeeeeeeeeeeeeeeeee"), std::string::npos)
      << r.output;

  auto nan = lines;
  nan[4].replace(nan[4].find("\"size\":[") + 8, 0, "NaN,");
  r = eval("--predictions " + write("nan.jsonl", nan));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("nan.jsonl: line 5: malformed JSON"), std::string::npos) << r.output;

  r = eval("--predictions " + write("ok.jsonl", lines) + " --overlap volume");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown overlap mode 'volume'"), std::string::npos) << r.output;
}

// The records checks through the CLI: each bad records file is exit code 2 and one line naming
// the file (and the line), never a successful empty or silently changed result.
TEST_F(CliEval, BadRecordFilesAreOneErrorLine) {
  const std::string header = "tracklet_token,sample_token,x,y,z,w,l,h,yaw,num_points_with_cues\n";
  auto with_tracker = lines;
  with_tracker[2].replace(with_tracker[2].find("\"tracker\":\"GT\""), 14, "\"tracker\":\"G\\nT\"");
  auto long_name = lines;
  long_name[1].replace(long_name[1].find("\"tracker\":\"GT\""), 14, "\"tracker\":\"" + std::string(300, 'n') + "\"");
  struct Case {
    std::string name, text, expected;
  };
  const std::vector<Case> cases = {
      {"empty.jsonl", "", "empty.jsonl: no records: the file is empty"},
      {"blank.jsonl", "\n\n", "blank.jsonl: no records: the file has only blank lines"},
      {"header.csv", header, "header.csv: no records: the file has only a header"},
      {"cues.csv", header + first_tracklet + "," + std::string(32, 'a') + ",1,2,3,1,1,1,0,3e9\n",
       "cues.csv: line 2: num_points_with_cues must be an integer in 0..100000000"},
      {"control.jsonl", [&] { std::string t; for (const auto& l : with_tracker) t += l + "\n"; return t; }(),
       "control.jsonl: line 3: field 'tracker' contains a control character (byte 1): \"G\\nT\""},
      {"long.jsonl", [&] { std::string t; for (const auto& l : long_name) t += l + "\n"; return t; }(),
       "long.jsonl: line 2: field 'tracker' is 300 bytes long, the limit is 64"},
      {"binary.csv", std::string("\x01\x02\x7f\xfe", 4) + ",x\n", "binary.csv: line 1 (header): unknown column \"\\x01\\x02\\x7f\\xfe\""},
  };
  for (const auto& c : cases) {
    const std::string path = (dir / c.name).string();
    sot::write_file_atomically(path, c.text);
    const auto r = eval("--predictions " + path + " --no-plots");
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find("sotbench: error: " + path.substr(0, path.size() - c.name.size()) + c.expected), std::string::npos)
        << c.name << ": " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << c.name << ": " << r.output;
    for (const char ch : r.output) EXPECT_TRUE(ch == '\n' || (ch >= 0x20 && ch < 0x7f)) << c.name;
  }
  // /dev/null is a file without records too.
  const auto r = eval("--predictions /dev/null --no-plots");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("/dev/null: no records"), std::string::npos) << r.output;
}

}  // namespace

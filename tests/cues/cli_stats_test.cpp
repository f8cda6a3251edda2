// `sotbench stats` and `sotbench cue-quality` on the generated tiny dataset: the Fig. 1 bins agree
// with `sotbench cues`, are identical on 1 and 2 threads, the PNG is written atomically and
// decodes; without --cues only the raw histogram; the association table's rows.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "src/core/atomic_file.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

const std::string kData = std::string(" --dataroot ") + SOTBENCH_TINY_ROOT + " --version v1.0-synth-tiny --split all";
const std::string kStats = std::string(SOTBENCH_BINARY) + " stats" + kData;

TEST(CliStats, BinsAgreeWithCuesAndDoNotDependOnThreads) {
  sot::testing::ScratchDir dir("cli-stats");
  const std::string one = dir.str() + "/one.json", two = dir.str() + "/two.json", png = dir.str() + "/fig1.png";
  const auto r1 = sot::testing::run_command(kStats + " --cues default --threads 1 --json " + one + " --png " + png);
  ASSERT_EQ(r1.exit_code, 0) << r1.output;
  EXPECT_NE(r1.output.find("raw + cues: <50 / 50-300 / >300"), std::string::npos) << r1.output;
  const auto r2 = sot::testing::run_command(kStats + " --cues default --threads 2 --json " + two);
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  EXPECT_EQ(sot::read_file(one), sot::read_file(two));
  // Written atomically: only the outputs are left in the folder.
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    ++files;
    EXPECT_TRUE(e.path() == one || e.path() == two || e.path() == png) << e.path();
  }
  EXPECT_EQ(files, 3u);
  const cv::Mat img = cv::imread(png, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 1800);

  const auto s = nlohmann::json::parse(sot::read_file(one));
  EXPECT_EQ(s["keyframes"].get<int>(), 20);
  EXPECT_EQ(s["annotations_whose_recount_differs_from_the_file"].get<int>(), 0);  // the generator counts with the same rule
  EXPECT_EQ(s["num_lidar_pts_sum"], s["num_lidar_pts_file_sum"]);
  std::size_t total = 0;
  for (const auto& [name, c] : s["categories"].items()) {
    std::size_t fine = 0, fine_cues = 0;
    for (const auto& v : c["raw_fine"]) fine += v.get<std::size_t>();
    for (const auto& v : c["raw_plus_cues_fine"]) fine_cues += v.get<std::size_t>();
    EXPECT_EQ(fine, c["annotations"].get<std::size_t>()) << name;
    EXPECT_EQ(fine_cues, c["annotations"].get<std::size_t>()) << name;
    total += c["annotations"].get<std::size_t>();
  }
  EXPECT_EQ(total, s["all"]["annotations"].get<std::size_t>());
  EXPECT_GT(s["all"]["raw"][0].get<int>(), s["all"]["raw_plus_cues"][0].get<int>());  // cues lower the share < 50

  // The same per-category bins as `sotbench cues` (one counting function for both).
  const std::string cues_json = dir.str() + "/cues.json";
  const auto rc = sot::testing::run_command(std::string(SOTBENCH_BINARY) + " cues" + kData + " --masks files --json " + cues_json);
  ASSERT_EQ(rc.exit_code, 0) << rc.output;
  const auto c = nlohmann::json::parse(sot::read_file(cues_json));
  ASSERT_EQ(c["categories"].size(), s["categories"].size());
  for (const auto& [name, cat] : c["categories"].items()) {
    EXPECT_EQ(cat["raw"], s["categories"][name]["raw"]) << name;
    EXPECT_EQ(cat["raw_plus_cues"], s["categories"][name]["raw_plus_cues"]) << name;
  }
  EXPECT_EQ(c["cues"], s["cues"]["cues"]);
}

TEST(CliStats, WithoutCuesOnlyTheRawHistogram) {
  sot::testing::ScratchDir dir("cli-stats-raw");
  const std::string json = dir.str() + "/raw.json";
  const auto r = sot::testing::run_command(kStats + " --json " + json);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("raw + cues"), std::string::npos) << r.output;
  const auto s = nlohmann::json::parse(sot::read_file(json));
  EXPECT_FALSE(s.contains("cues"));
  EXPECT_FALSE(s["all"].contains("raw_plus_cues"));
  EXPECT_GT(s["all"]["annotations"].get<int>(), 100);
}

TEST(CliCueQuality, RowsPerMaskSourceAndAssociation) {
  sot::testing::ScratchDir dir("cli-cue-quality");
  const std::string json = dir.str() + "/q.json";
  const auto r = sot::testing::run_command(std::string(SOTBENCH_BINARY) + " cue-quality" + kData + " --associations nearest robust --json " + json);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto q = nlohmann::json::parse(sot::read_file(json));
  ASSERT_EQ(q["rows"].size(), 4u);  // files, oracle x nearest, robust
  for (const auto& row : q["rows"]) {
    const auto cues = row["cues"].get<std::size_t>(), own = row["cues_with_own_box"].get<std::size_t>();
    EXPECT_GT(cues, 1000u) << row.dump();
    EXPECT_EQ(row["inside_own_box_1_2"].get<std::size_t>() + row["behind_own_box"].get<std::size_t>() +
                  row["in_front_of_own_box"].get<std::size_t>() + row["off_own_box"].get<std::size_t>(), own) << row.dump();
    if (row["masks"] == "oracle") EXPECT_EQ(own, cues) << "every oracle mask names its box";
    else EXPECT_GT(own, cues / 2) << "most of the segmentor's masks name an annotation";
    EXPECT_GT(row["share_inside_own_box_1_2"].get<double>(), 0.5) << row.dump();
    EXPECT_GT(row["median_behind_m"].get<double>(), 0.0) << row.dump();
  }
}

}  // namespace

namespace {

// The fidelity table of the tiny fixture's generation report (src/app/fidelity.hpp) states the same
// numbers as `sotbench tracklets` and `sotbench stats --cues default` on the val split.
TEST(CliStats, GenerationReportFidelityAgreesWithStatsAndTracklets) {
  sot::testing::ScratchDir dir("cli-stats-fidelity");
  const std::string root = SOTBENCH_TINY_ROOT;
  const auto report = nlohmann::json::parse(sot::read_file(root + "/generation_report.json"));
  ASSERT_TRUE(report.contains("fidelity")) << report.dump(1);
  const auto& fidelity = report["fidelity"];
  EXPECT_EQ(fidelity["split"], "val");
  const double scenes = fidelity["scenes"].get<double>();
  EXPECT_EQ(scenes, 2.0);  // the tiny preset's two (val-named) scenes, not the official list's 150
  const auto& rows = fidelity["statistics"];
  ASSERT_EQ(rows.size(), 9u) << fidelity.dump(1);  // five categories, their total, three Fig. 1 shares

  const std::string fp = dir.str() + "/fp.json", stats = dir.str() + "/stats.json";
  const std::string data = std::string(" --dataroot ") + root + " --version v1.0-synth-tiny --split val";
  ASSERT_EQ(sot::testing::run_command(std::string(SOTBENCH_BINARY) + " tracklets" + data + " --json " + fp).exit_code, 0);
  const auto f = nlohmann::json::parse(sot::read_file(fp));
  double total = 0;
  for (std::size_t i = 0; i < 5; ++i) {
    const std::string category = rows[i]["statistic"].get<std::string>().substr(0, rows[i]["statistic"].get<std::string>().find(' '));
    long frames = -1;
    for (const auto& c : f["categories"])
      if (c["category"] == category) frames = c["frames"].get<long>();
    ASSERT_GE(frames, 0) << category;
    EXPECT_DOUBLE_EQ(rows[i]["generated"].get<double>(), static_cast<double>(frames) * 150.0 / scenes) << category;
    total += rows[i]["generated"].get<double>();
    const auto band = rows[i]["band"];
    EXPECT_NEAR(band[0].get<double>(), 0.9 * rows[i]["published"].get<double>(), 1e-6);
    EXPECT_EQ(rows[i]["within_band"].get<bool>(), rows[i]["generated"] >= band[0] && rows[i]["generated"] <= band[1]);
  }
  EXPECT_NEAR(rows[5]["generated"].get<double>(), total, 1e-6);
  // Over two scenes: the spread of the sums is measured, and none is negative.
  EXPECT_GT(rows[0]["standard_error"].get<double>(), 0.0);
  for (const auto& r : rows) EXPECT_GE(r["standard_error"].get<double>(), 0.0) << r.dump();
  EXPECT_EQ(rows[0]["published"].get<double>(), 64159.0);  // the paper's Table I header

  ASSERT_EQ(sot::testing::run_command(std::string(SOTBENCH_BINARY) + " stats" + data + " --cues default --json " + stats).exit_code, 0);
  const auto s = nlohmann::json::parse(sot::read_file(stats));
  const auto& car = s["categories"]["Car"];
  const double n = car["annotations"].get<double>();
  ASSERT_GT(n, 0);
  EXPECT_DOUBLE_EQ(rows[6]["generated"].get<double>(), car["raw"][0].get<double>() / n);
  EXPECT_DOUBLE_EQ(rows[7]["generated"].get<double>(), car["raw"][2].get<double>() / n);
  EXPECT_DOUBLE_EQ(rows[8]["generated"].get<double>(), car["raw_plus_cues"][0].get<double>() / n);
  EXPECT_DOUBLE_EQ(rows[6]["published"].get<double>(), 0.81);  // Fig. 1

  // The Markdown beside it holds both tables.
  const std::string md = sot::read_file(root + "/generation_report.md");
  EXPECT_NE(md.find("## Difficulty"), std::string::npos) << md;
  EXPECT_NE(md.find("## Fidelity"), std::string::npos) << md;
  EXPECT_NE(md.find("| Car frames per 150 scenes |"), std::string::npos) << md;
}

}  // namespace

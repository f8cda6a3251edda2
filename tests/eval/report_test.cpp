// Reports: the Table I layout, marks, the paper side by side, CSV/JSON contents, PNG output.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/evaluate.hpp"
#include "eval/paper_reference.hpp"
#include "eval/report.hpp"
#include "src/core/atomic_file.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/shifted_run.hpp"

namespace {

using namespace sot::eval;

GroundTruth report_gt() {
  GroundTruth gt;
  gt.categories = {"Car", "Pedestrian"};
  gt.protocol_lines = {"Dataset: version v-test, split val, rule first annotation has >= 1 lidar point"};
  for (int i = 0; i < 4; ++i) {
    GtTracklet t;
    t.token = sot::make_token("inst", i);
    t.category = i < 3 ? "Car" : "Pedestrian";
    t.scene = "scene-1";
    t.initial_range = 10.0 + 15.0 * i;
    for (int f = 0; f < 5; ++f)
      t.frames.push_back({sot::make_token("smp", i * 10 + f), sot::Box::from_yaw({10.0 * i + f, 0, 0}, {2, 4, 1.5}, 0.0), 40 + 100 * f});
    gt.tracklets.push_back(std::move(t));
  }
  return gt;
}

TrackRecordSet shifted(const GroundTruth& gt, const std::string& tracker, double dx) { return sot::testing::shifted_run(gt, tracker, dx); }

struct Reports : ::testing::Test {
  GroundTruth gt = report_gt();
  GroundTruthIndex index{gt};
  EvalResult result = evaluate(index, {shifted(gt, "MVCTrack", 0.2), shifted(gt, "M2Track", 0.6), shifted(gt, "Mine_1", 1.0)}, {});
  ReportOptions options = [] {
    ReportOptions o;
    o.paper_reference = true;
    o.inputs = {"preds.jsonl"};
    return o;
  }();
};

TEST_F(Reports, MarkdownHasTheTableOneLayoutAndStartsWithTheFingerprint) {
  const std::string md = render_markdown(result, options);
  EXPECT_EQ(md.rfind("# OPE evaluation (Success / Precision)\n\n## Protocol fingerprint\n\n- Dataset: version v-test", 0), 0u);
  EXPECT_NE(md.find("- Evaluated tracklets / frames: Car 3 / 15; Pedestrian 1 / 5; total 4 / 20"), std::string::npos);
  EXPECT_NE(md.find("- Overlap: reference: 3D IoU"), std::string::npos);
  EXPECT_NE(md.find("| Tracker | Car [15] | Pedestrian [5] | Mean [20] |"), std::string::npos);
  // The closest tracker is best (bold) everywhere, the next one second (underlined).
  const auto mvc = md.find("\n| MVCTrack | **");
  ASSERT_NE(mvc, std::string::npos);
  EXPECT_NE(md.find("\n| M2Track | <u>"), std::string::npos);
  // Paper rows follow matched trackers, with the difference; unmatched trackers have none.
  // Columns other than Table I's five: the paper's Mean (over those five) is not shown.
  EXPECT_NE(md.find("| &nbsp;&nbsp;paper: MVCTrack | 66.76 / 73.76 | 47.34 / 76.64 | - / - |"), std::string::npos);
  EXPECT_NE(md.find("| &nbsp;&nbsp;paper: M2Track | 55.85 / 65.09 |"), std::string::npos);
  EXPECT_NE(md.find("difference (ours - paper)"), std::string::npos);
  EXPECT_EQ(md.find("paper: Mine"), std::string::npos);
  EXPECT_NE(md.find("Mine\\_1"), std::string::npos);  // escaped
  // All tied (every tracker is perfect on the < 50 pts frames, only first frames): no marks.
  EXPECT_NE(md.find("| MVCTrack | < 50 pts | 4 | 100.00 / 100.00 |"), std::string::npos);
  // Range table with Table IV rows for M2Track / MVCTrack.
  EXPECT_NE(md.find("| &nbsp;&nbsp;paper: MVCTrack <30m |  |  | 73.23 / 80.42 | 55.24 / 83.00 | - / - |"), std::string::npos);
}

TEST_F(Reports, LatexUsesBooktabsAndMarks) {
  const std::string tex = render_latex(result, options);
  EXPECT_EQ(tex.rfind("% OPE evaluation", 0), 0u);
  EXPECT_NE(tex.find("%   Dataset: version v-test"), std::string::npos);
  EXPECT_NE(tex.find("\\toprule\nTracker & Car [15] & Pedestrian [5] & Mean [20] \\\\\n\\midrule\n"), std::string::npos);
  EXPECT_NE(tex.find("MVCTrack & \\textbf{"), std::string::npos);
  EXPECT_NE(tex.find("M2Track & \\underline{"), std::string::npos);
  EXPECT_NE(tex.find("Mine\\_1 & "), std::string::npos);
  EXPECT_NE(tex.find("\\bottomrule"), std::string::npos);
}

TEST_F(Reports, CsvAndJsonCarryEveryNumber) {
  const auto& main = result.tables[0];
  const auto car = *finalize(main.rows[0].cells[0]);
  const std::string csv = render_csv(result, options);
  EXPECT_EQ(csv.rfind("# OPE evaluation", 0), 0u);
  char expect[200];
  std::snprintf(expect, sizeof expect, "\nmain,ours,MVCTrack,MVCTrack,,,Car,15,%.10g,%.10g,", car.success, car.precision);
  EXPECT_NE(csv.find(expect), std::string::npos) << expect;
  EXPECT_NE(csv.find("\nmain,paper,paper: MVCTrack,,,,Car,,66.76,73.76,"), std::string::npos);

  const auto j = nlohmann::json::parse(render_json(result, options));
  EXPECT_EQ(j["protocol"][0], "Dataset: version v-test, split val, rule first annotation has >= 1 lidar point");
  const auto& row = j["tables"][0]["rows"][0];
  EXPECT_EQ(row["label"], "MVCTrack");
  EXPECT_EQ(row["cells"]["Car"]["frames"], 15);
  EXPECT_DOUBLE_EQ(row["cells"]["Car"]["success"].get<double>(), car.success);
  EXPECT_EQ(row["cells"]["Car"]["success_curve"].size(), 21u);
  EXPECT_EQ(j["config"]["overlap_mode"], "reference");
  // The per-tracklet scores are tracklets.csv's; results.json has them only when asked.
  EXPECT_FALSE(j.contains("tracklets"));
  auto with = options;
  with.json_tracklets = true;
  const auto jt = nlohmann::json::parse(render_json(result, with));
  ASSERT_EQ(jt["tracklets"].size(), 12u);  // 3 runs x 4 tracklets
  EXPECT_EQ(jt["tracklets"][0]["tracker"], "MVCTrack");
  EXPECT_EQ(jt["notes"], j["notes"]);
  EXPECT_EQ(jt["tables"], j["tables"]);

  const std::string tracklets = render_tracklets_csv(result, options);
  EXPECT_NE(tracklets.find("\nMVCTrack,," + sot::make_token("inst", 0).str() + ",Car,scene-1,10,5,"), std::string::npos);
  // Grouped by tracklet: the 12 data lines are 4 blocks of the 3 runs, each block one token.
  std::istringstream lines(tracklets);
  std::vector<std::string> tokens;
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("tracker,", 0) == 0) continue;
    const auto a = line.find(',', line.find(',') + 1) + 1;
    tokens.push_back(line.substr(a, line.find(',', a) - a));
  }
  ASSERT_EQ(tokens.size(), 12u);
  for (std::size_t i = 0; i < tokens.size(); ++i) EXPECT_EQ(tokens[i], tokens[i - i % 3]) << i;
  EXPECT_EQ(std::set<std::string>(tokens.begin(), tokens.end()).size(), 4u);
}

TEST_F(Reports, WritesEveryFileAndPngPlots) {
  sot::testing::ScratchDir scratch("report-test");
  if (std::getenv("SOTBENCH_KEEP_REPORT")) scratch.keep();
  const std::string dir = scratch / "out";
  const auto files = write_reports(result, dir, options);
  // 6 text files + success/precision for Mean, Car, Pedestrian + the two drift curves
  EXPECT_EQ(files.size(), 6u + 2u * 3u + 2u);
  const std::string png = sot::read_file(dir + "/success_Mean.png");
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned char>(png[at]) << 24) | (static_cast<unsigned char>(png[at + 1]) << 16) |
           (static_cast<unsigned char>(png[at + 2]) << 8) | static_cast<unsigned char>(png[at + 3]);
  };
  EXPECT_EQ(be32(16), 1000u);  // IHDR width
  EXPECT_EQ(be32(20), 760u);   // IHDR height
}

TEST_F(Reports, PaperRowsForVariablesAndSmallObjects) {
  // Strategy runs (Table II) and a Bicycle column (Table III next to Table I).
  GroundTruth g2 = report_gt();
  g2.categories = {"Pedestrian", "Bicycle"};
  for (auto& t : g2.tracklets) t.category = t.category == "Car" ? "Bicycle" : "Pedestrian";
  const GroundTruthIndex i2(g2);
  TrackRecordSet s1 = shifted(g2, "MVCTrack", 0.3), s3 = shifted(g2, "MVCTrack", 0.1);
  s1.runs[0].variant = "s1";
  s3.runs[0].variant = "s3";
  s1.var_sets.push_back({{"strategy", "1"}});
  s3.var_sets.push_back({{"strategy", "3"}});
  for (auto& r : s1.records) r.vars = 1;
  for (auto& r : s3.records) r.vars = 1;
  const EvalResult res = evaluate(i2, {s1, s3, shifted(g2, "MVCTrack", 0.2)}, {});
  const std::string md = render_markdown(res, options);
  EXPECT_NE(md.find("| | &nbsp;&nbsp;paper: strategy 3 |  | 47.34 / 76.64 | - / - | - / - |"), std::string::npos) << md;
  EXPECT_NE(md.find("| | &nbsp;&nbsp;paper: strategy 1 |  | 45.59 / 74.64 | - / - | - / - |"), std::string::npos) << md;
  EXPECT_NE(md.find("| &nbsp;&nbsp;paper: MVCTrack | 47.34 / 76.64 | 52.16 / 77.21 | - / - |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 1 | MVCTrack [s1] | 20 |"), std::string::npos) << md;
}

TEST(PaperReference, MatchesTrackerNames) {
  const auto& p = paper_tables();
  EXPECT_EQ(p.table1_frames.at("Mean"), 117278);
  EXPECT_EQ(find_paper_row(p, "m2track", {})->tracker, "M2Track");
  EXPECT_EQ(find_paper_row(p, "P2P", {})->tracker, "Baseline (P2P, reimplemented)");
  EXPECT_EQ(find_paper_row(p, "baseline", {})->tracker, "Baseline (P2P, reimplemented)");
  EXPECT_EQ(find_paper_row(p, "ours", {{"ours", "MVCTrack"}})->tracker, "MVCTrack");
  EXPECT_EQ(find_paper_row(p, "unknown-tracker", {}), nullptr);
  EXPECT_FALSE(find_paper_row(p, "V2B", {})->results.at("Bus").has_value());
  EXPECT_EQ(find_paper_range_row(p, "M2Track", ">= 30 m")->results.at("Car")->success, 57.24);
  EXPECT_EQ(find_paper_var_row(p, "strategy", "2")->results.at("Car")->success, 65.59);
  EXPECT_EQ(find_paper_var_row(p, "resolution", "800x450")->results.at("Pedestrian")->precision, 75.31);
  EXPECT_EQ(find_paper_var_row(p, "lambda", "120"), nullptr);
  EXPECT_EQ(find_paper_small_objects_row(p, "M2Track")->results.at("Bicycle")->success, 36.32);
}

}  // namespace

// `sotbench render-tracklets` on a run of the generated tiny preset (CTest fixture tiny_dataset):
// kalman and p2p-style, cues off and on (mask files). The picture decodes with the size the
// layout gives, holds pixels of every box and point colour, names the runs the defaults promise,
// shows the per-tracklet Success of the run's own report, and is the same bytes on every run.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "eval/tracklet_picture.hpp"
#include "src/core/atomic_file.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

using sot::testing::run_command;
using sot::testing::kBin;

struct CliRenderTracklets : ::testing::Test {
  static inline sot::testing::ScratchDir* dir = nullptr;
  static inline std::string run_dir;

  static void SetUpTestSuite() {
    dir = new sot::testing::ScratchDir("cli-render-tracklets");
    nlohmann::json j = nlohmann::json::parse(R"({
      "dataset": {"version": "v1.0-synth-tiny"}, "split": "all", "categories": ["all"],
      "trackers": [{"name": "kalman"}, {"name": "p2p-style"}],
      "variants": [{"cues": false}, {"cues": true, "masks": "files", "config": {"lambda": 40}}]})");
    j["dataset"]["dataroot"] = SOTBENCH_TINY_ROOT;
    const std::string config = (dir->path() / "experiment.json").string();
    sot::write_file_atomically(config, j.dump(2));
    run_dir = (dir->path() / "run").string();
    const auto r = run_command(kBin + " run --config " + config + " --out " + run_dir + " --threads 2");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() {
    delete dir;
    dir = nullptr;
  }
  static sot::testing::CommandResult render(const std::string& args) {
    return run_command(kBin + " render-tracklets --run " + run_dir + " " + args);
  }
};

int count_colour(const cv::Mat& img, int from_row, const sot::eval::Bgr& c) {
  int n = 0;
  for (int y = from_row; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) n += img.at<cv::Vec3b>(y, x) == cv::Vec3b(c[0], c[1], c[2]);
  return n;
}

// The run's report, tracklets.csv: tracker, variant, tracklet_token, ..., success (column 7).
std::vector<std::vector<std::string>> report_rows(const std::string& run) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(sot::read_file(run + "/report/tracklets.csv"));
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    if (cells.size() == 9) rows.push_back(cells);
  }
  return rows;
}

// Success of (tracker, variant, tracklet whose token starts with `prefix`).
double report_success(const std::vector<std::vector<std::string>>& rows, const std::string& tracker, const std::string& variant,
                      const std::string& prefix) {
  for (const auto& r : rows)
    if (r[0] == tracker && r[1] == variant && r[2].rfind(prefix, 0) == 0) return std::stod(r[7]);
  ADD_FAILURE() << "no row for " << tracker << " " << variant << " " << prefix;
  return -1;
}

// A row title line of the command's output: "  CATEGORY TOKEN8 ...p2p-style [cues-off]: Success A;
// p2p-style [cues-on]: Success B" (parsed by hand: GCC 12's std::regex trips -Wmaybe-uninitialized
// in the sanitizer build).
struct RowTitle {
  std::string token;
  double success_off = 0, success_on = 0;
};
std::optional<RowTitle> parse_row_title(const std::string& line) {
  if (line.size() < 3 || line.compare(0, 2, "  ") != 0) return std::nullopt;
  std::size_t i = 2;
  while (i < line.size() && std::isalpha(static_cast<unsigned char>(line[i]))) ++i;
  if (i == 2 || i + 9 > line.size() || line[i] != ' ') return std::nullopt;
  const std::string token = line.substr(i + 1, 8);
  if (token.find_first_not_of("0123456789abcdef") != std::string::npos || (i + 9 < line.size() && line[i + 9] != ' ')) return std::nullopt;
  const std::string off = "p2p-style [cues-off]: Success ", on = "; p2p-style [cues-on]: Success ";
  const auto a = line.find(off), b = line.find(on);
  if (a == std::string::npos || b == std::string::npos || b < a) return std::nullopt;
  const auto number = [](const std::string& text) -> std::optional<double> {
    if (text.empty() || text.find_first_not_of("0123456789.") != std::string::npos) return std::nullopt;
    return std::stod(text);
  };
  const auto x = number(line.substr(a + off.size(), b - a - off.size())), y = number(line.substr(b + on.size()));
  if (!x || !y) return std::nullopt;
  return RowTitle{token, *x, *y};
}

TEST_F(CliRenderTracklets, DefaultRunsPickedTrackletsAndThePicture) {
  const std::string out = (dir->path() / "picked.png").string();
  const auto r = render("--pick 2 --frames 4 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The first tracker that reads points, without and with cues (kalman reads none).
  EXPECT_NE(r.output.find("runs 'p2p-style [cues-off]' 'p2p-style [cues-on]', cues of variant 'cues-on'"), std::string::npos) << r.output;
  const cv::Mat img = cv::imread(out, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  sot::eval::TrackletPicture layout;
  layout.runs = {"p2p-style [cues-off]", "p2p-style [cues-on]"};
  layout.cue_label = "virtual cues (cues-on)";
  layout.panels_per_row = 4;
  layout.rows.resize(2);
  const auto [width, height] = sot::eval::picture_size(layout);
  EXPECT_EQ(img.cols, width);
  EXPECT_EQ(img.rows, height);
  EXPECT_NE(r.output.find("(" + std::to_string(width) + " x " + std::to_string(height) + " px): 2 tracklet(s)"), std::string::npos);
  // Below the legend: the boxes of both runs, the GT box, raw points and cues.
  const int panels_top = sot::eval::panel_origin(layout, 0, 0).second;
  for (const auto& c : {sot::eval::run_colour(0), sot::eval::run_colour(1), sot::eval::kGtColour, sot::eval::kRawColour, sot::eval::kCueColour})
    EXPECT_GT(count_colour(img, panels_top, c), 20) << int(c[0]) << "," << int(c[1]) << "," << int(c[2]);
  EXPECT_EQ(count_colour(img, panels_top, sot::eval::run_colour(2)), 0) << "a third run's colour";

  // Each row's Success is the run's report's per-tracklet number.
  const auto report = report_rows(run_dir);
  int rows = 0;
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);) {
    const auto row = parse_row_title(line);
    if (!row) continue;
    ++rows;
    EXPECT_NEAR(row->success_off, report_success(report, "p2p-style", "cues-off", row->token), 0.005) << line;
    EXPECT_NEAR(row->success_on, report_success(report, "p2p-style", "cues-on", row->token), 0.005) << line;
  }
  EXPECT_EQ(rows, 2) << r.output;

  // The same picture on another run of the command and on one thread.
  const std::string again = (dir->path() / "again.png").string();
  ASSERT_EQ(render("--pick 2 --frames 4 --threads 1 --out " + again).exit_code, 0);
  EXPECT_EQ(sot::read_file(again), sot::read_file(out));
}

TEST_F(CliRenderTracklets, NamedTrackletAndRunsAndTheDefaultOutput) {
  // A token prefix from the run's predictions; one run, drawn in the first colour only.
  const std::string predictions = sot::read_file(run_dir + "/predictions.jsonl");
  const auto at = predictions.find("\"tracklet_token\":\"");
  ASSERT_NE(at, std::string::npos);
  const std::string token = predictions.substr(at + 18, 32);
  const auto r = render("--tracklet " + token.substr(0, 10) + " --runs kalman/cues-on --frames 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(" " + token.substr(0, 8) + " ("), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("runs 'kalman [cues-on]', cues of variant 'cues-on'"), std::string::npos) << r.output;
  const cv::Mat img = cv::imread(run_dir + "/tracklets.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty()) << "the default --out is RUN/tracklets.png";
  sot::eval::TrackletPicture layout;
  layout.runs = {"kalman [cues-on]"};
  layout.cue_label = "virtual cues (cues-on)";
  layout.panels_per_row = 2;
  layout.rows.resize(1);
  EXPECT_EQ(img.cols, sot::eval::picture_size(layout).first);
  EXPECT_EQ(img.rows, sot::eval::picture_size(layout).second);
  const int panels_top = sot::eval::panel_origin(layout, 0, 0).second;
  EXPECT_GT(count_colour(img, panels_top, sot::eval::run_colour(0)), 20);
  EXPECT_EQ(count_colour(img, panels_top, sot::eval::run_colour(1)), 0);
  std::filesystem::remove(run_dir + "/tracklets.png");
}

}  // namespace

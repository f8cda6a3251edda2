// Fig. 1 (a) drawn with OpenCV (as eval/report_plots.cpp draws the curves; no plotting library).
#include "src/cues/point_stats_plot.hpp"
#include "src/core/png.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace sot::cues {
namespace {

constexpr int kPanelW = 900, kPanelH = 420, kLeft = 80, kRight = 20, kTop = 70, kBottom = 70, kTitleH = 60;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kRaw{40, 39, 214}, kCues{180, 119, 31}, kInk{30, 30, 30}, kGrid{225, 225, 225};

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, int thickness = 1, cv::Scalar color = kInk) {
  cv::putText(img, s, at, kFont, scale, color, thickness, cv::LINE_AA);
}
int text_width(const std::string& s, double scale, int thickness = 1) {
  int base = 0;
  return cv::getTextSize(s, kFont, scale, thickness, &base).width;
}
std::string percent(double share) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.0f%%", 100.0 * share);
  return buf;
}
// The fine bins' short labels: the lower edge ("1k" for 1000).
std::string lower_edge(std::size_t bin) {
  const int v = kFineBinLower[bin];
  std::string s = v >= 1000 ? std::to_string(v / 1000) + "k" : std::to_string(v);
  return bin + 1 == kFineBinLower.size() ? s + "+" : s;
}

void draw_panel(cv::Mat& img, cv::Point origin, const std::string& name, const PointHistogram& h, bool with_cues) {
  const int pw = kPanelW - kLeft - kRight, ph = kPanelH - kTop - kBottom;
  const std::size_t nb = kFineBinLower.size();
  const double n = std::max<double>(1.0, static_cast<double>(h.annotations));
  double ymax = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    ymax = std::max(ymax, static_cast<double>(h.raw_fine[b]) / n);
    if (with_cues) ymax = std::max(ymax, static_cast<double>(h.with_cues_fine[b]) / n);
  }
  ymax = std::max(0.1, std::ceil(ymax * 10.0 + 1e-9) / 10.0);  // the next 10%
  const auto y_of = [&](double share) { return origin.y + kTop + static_cast<int>(std::lround((1.0 - share / ymax) * ph)); };
  const double bw = static_cast<double>(pw) / static_cast<double>(nb);
  const auto x_of = [&](double bin) { return origin.x + kLeft + static_cast<int>(std::lround(bin * bw)); };
  for (double y = 0; y <= ymax + 1e-9; y += 0.1) {
    cv::line(img, {x_of(0), y_of(y)}, {x_of(static_cast<double>(nb)), y_of(y)}, kGrid, 1);
    const std::string s = percent(y);
    text(img, s, {x_of(0) - text_width(s, 0.5) - 8, y_of(y) + 6}, 0.5);
  }
  for (std::size_t b = 0; b < nb; ++b) {
    const double raw = static_cast<double>(h.raw_fine[b]) / n, cues = static_cast<double>(h.with_cues_fine[b]) / n;
    const int x0 = x_of(static_cast<double>(b) + 0.1), x1 = x_of(static_cast<double>(b) + (with_cues ? 0.5 : 0.9));
    if (raw > 0) cv::rectangle(img, {x0, y_of(raw)}, {x1, y_of(0)}, kRaw, cv::FILLED);
    if (with_cues && cues > 0) cv::rectangle(img, {x1, y_of(cues)}, {x_of(static_cast<double>(b) + 0.9), y_of(0)}, kCues, cv::FILLED);
    const std::string label = lower_edge(b);
    text(img, label, {x_of(static_cast<double>(b) + 0.5) - text_width(label, 0.5) / 2, y_of(0) + 22}, 0.5);
  }
  // The coarse edges: 50 (bin 6) and 301 (bin 9).
  for (const int edge : {6, 9}) {
    for (int y = y_of(ymax); y < y_of(0); y += 12) cv::line(img, {x_of(edge), y}, {x_of(edge), std::min(y + 6, y_of(0))}, {90, 90, 90}, 2);
  }
  cv::rectangle(img, {x_of(0), y_of(ymax)}, {x_of(static_cast<double>(nb)), y_of(0)}, {60, 60, 60}, 2);
  text(img, "points in the box (bin lower edge)", {x_of(0) + pw / 2 - text_width("points in the box (bin lower edge)", 0.55) / 2, y_of(0) + 52}, 0.55);
  // Title: the category, its annotations and the coarse shares.
  const auto coarse = [&](const std::array<std::size_t, 3>& c) {
    return percent(static_cast<double>(c[0]) / n) + " / " + percent(static_cast<double>(c[1]) / n) + " / " + percent(static_cast<double>(c[2]) / n);
  };
  text(img, name + " (" + std::to_string(h.annotations) + " annotations)", {origin.x + kLeft, origin.y + 28}, 0.75, 2);
  int x = origin.x + kLeft;
  const auto put = [&](const std::string& s, cv::Scalar colour) {
    text(img, s, {x, origin.y + 54}, 0.55, 1, colour);
    x += text_width(s, 0.55) + 12;
  };
  put("< 50 / 50-300 / > 300 points:", kInk);
  put("raw " + coarse(h.raw), kRaw);
  if (with_cues) put("raw + cues " + coarse(h.with_cues), kCues);
}

}  // namespace

std::string render_points_histogram_png(const std::map<std::string, PointHistogram>& by_category, bool with_cues,
                                        const std::string& title) {
  const int panels = std::max<int>(1, static_cast<int>(by_category.size()));
  const int cols = panels > 1 ? 2 : 1, rows = (panels + cols - 1) / cols;
  cv::Mat img(kTitleH + rows * kPanelH, cols * kPanelW, CV_8UC3, cv::Scalar(255, 255, 255));
  text(img, title, {20, 40}, 0.9, 2);
  // Legend at the title's right.
  int x = img.cols - 20 - (with_cues ? 420 : 200);
  cv::rectangle(img, {x, 22}, {x + 24, 42}, kRaw, cv::FILLED);
  text(img, "raw points", {x + 32, 40}, 0.65);
  if (with_cues) {
    x += 200;
    cv::rectangle(img, {x, 22}, {x + 24, 42}, kCues, cv::FILLED);
    text(img, "raw + virtual cues", {x + 32, 40}, 0.65);
  }
  int i = 0;
  for (const auto& [name, h] : by_category) {
    draw_panel(img, {(i % cols) * kPanelW, kTitleH + (i / cols) * kPanelH}, name, h, with_cues);
    ++i;
  }
  return encode_png(img);
}

}  // namespace sot::cues

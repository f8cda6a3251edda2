#include "eval/tracklet_picture.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "eval/overlap.hpp"
#include "src/core/png.hpp"

namespace sot::eval {

namespace {

constexpr int kMargin = 10, kGap = 6, kRowGap = 14, kTitleHeight = 46, kLegendLine = 24, kMinWidth = 720;
constexpr double kBandBelowTopM = 0.5, kBandAboveBottomM = 0.15;  // height band of the drawn points [m]
constexpr int kGtThickness = 3, kRunThickness = 2;
const auto kPictureFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Scalar scalar(const Bgr& c) { return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])}; }

struct LegendItem {
  std::string text;
  Bgr colour;
};

std::vector<LegendItem> legend_items(const TrackletPicture& p) {
  std::vector<LegendItem> items{{"raw LiDAR points", kRawColour}};
  if (!p.cue_label.empty()) items.push_back({p.cue_label, kCueColour});
  items.push_back({"GT box", kGtColour});
  for (std::size_t i = 0; i < p.runs.size(); ++i) items.push_back({p.runs[i], run_colour(i)});
  return items;
}

int text_width(const std::string& text, double scale, int thickness) {
  int baseline = 0;
  return cv::getTextSize(text, kPictureFont, scale, thickness, &baseline).width;
}

int picture_width(const TrackletPicture& p) {
  return std::max(kMinWidth, 2 * kMargin + p.panels_per_row * p.panel_px + (p.panels_per_row - 1) * kGap);
}

// The legend's items laid out in lines that fit the width: (line, x) per item.
std::vector<std::pair<int, int>> legend_layout(const TrackletPicture& p, const std::vector<LegendItem>& items) {
  const int width = picture_width(p);
  std::vector<std::pair<int, int>> at;
  int line = 0, x = kMargin;
  for (const LegendItem& item : items) {
    const int w = 22 + text_width(item.text, 0.5, 1) + 18;
    if (x > kMargin && x + w > width - kMargin) ++line, x = kMargin;
    at.emplace_back(line, x);
    x += w;
  }
  return at;
}

int legend_height(const TrackletPicture& p) {
  const auto at = legend_layout(p, legend_items(p));
  return (at.empty() ? 1 : at.back().first + 1) * kLegendLine + 6;
}

int row_height(const TrackletPicture& p) { return kTitleHeight + p.panel_px + kRowGap; }

void put(cv::Mat& img, const std::string& text, cv::Point at, double scale, const Bgr& colour, int thickness = 1) {
  cv::putText(img, text, at, kPictureFont, scale, scalar(colour), thickness, cv::LINE_AA);
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

void draw_box(cv::Mat& panel, const Box& gt, const Box& box, double scale, const Bgr& colour, int thickness) {
  const auto corners = box.corners();
  const double c = panel.cols / 2.0;
  const auto px = [&](const Eigen::Vector3d& global) {
    const Eigen::Vector3d l = gt.to_local(global);
    return cv::Point(static_cast<int>(std::lround(c + l.x() * scale)), static_cast<int>(std::lround(c - l.y() * scale)));
  };
  for (std::size_t i = 0; i < 4; ++i) cv::line(panel, px(corners[i]), px(corners[(i + 1) % 4]), scalar(colour), thickness, cv::LINE_8);
  // Heading: centre to the middle of the front face (corners 0 and 1 are at +l/2).
  cv::line(panel, px(box.center), px(0.5 * (corners[0] + corners[1])), scalar(colour), std::max(1, thickness - 1), cv::LINE_8);
}

void draw_points(cv::Mat& panel, const TrackletPanel& tp, double scale, bool cues) {
  const contracts::Frame& f = *tp.points;
  const double c = panel.cols / 2.0, half_h = tp.gt.height() / 2.0;
  const auto colour = cues ? kCueColour : kRawColour;
  for (Eigen::Index i = 0; i < f.points.size(); ++i) {
    if ((f.source[static_cast<std::size_t>(i)] == contracts::PointSource::cue) != cues) continue;
    const Eigen::Vector3d l = tp.gt.to_local(f.points.xyz.col(i));
    if (l.z() < -half_h + kBandAboveBottomM || l.z() > half_h + kBandBelowTopM) continue;
    const long x = std::lround(c + l.x() * scale), y = std::lround(c - l.y() * scale);
    for (long dy = 0; dy < 2; ++dy)
      for (long dx = 0; dx < 2; ++dx)
        if (x + dx >= 0 && x + dx < panel.cols && y + dy >= 0 && y + dy < panel.rows)
          panel.at<cv::Vec3b>(static_cast<int>(y + dy), static_cast<int>(x + dx)) = cv::Vec3b(colour[0], colour[1], colour[2]);
  }
}

void draw_panel(cv::Mat& panel, const TrackletPicture& p, const TrackletRow& row, const TrackletPanel& tp) {
  panel.setTo(cv::Scalar(250, 250, 250));
  cv::rectangle(panel, {0, 0}, {panel.cols - 1, panel.rows - 1}, cv::Scalar(200, 200, 200), 1);
  const double scale = panel.cols / (2.0 * row.half_extent_m);  // [px/m]
  // Boxes under the points (a LiDAR sees an object's surface, which is on its box's outline), the
  // cues under the raw points.
  draw_box(panel, tp.gt, tp.gt, scale, kGtColour, kGtThickness);
  for (std::size_t r = 0; r < tp.runs.size(); ++r)
    if (tp.runs[r]) draw_box(panel, tp.gt, *tp.runs[r], scale, run_colour(r), kRunThickness);
  draw_points(panel, tp, scale, true);
  draw_points(panel, tp, scale, false);
  // Text: the frame, the points in the GT box, each run's overlap.
  int y = 16;
  put(panel, "frame " + std::to_string(tp.frame) + " / " + std::to_string(row.frames - 1), {6, y}, 0.42, kGtColour);
  y += 16;
  put(panel, "in GT box: " + std::to_string(tp.raw_in_gt) + " raw" + (p.cue_label.empty() ? "" : " + " + std::to_string(tp.cues_in_gt) + " cues"),
      {6, y}, 0.42, kGtColour);
  for (std::size_t r = 0; r < tp.runs.size(); ++r) {
    y += 16;
    std::string text = "no record";
    if (tp.runs[r]) {
      text = "IoU " + fixed(overlap(tp.gt, *tp.runs[r]), 2);
      const Eigen::Vector3d l = tp.gt.to_local(tp.runs[r]->center);
      if (std::max(std::abs(l.x()), std::abs(l.y())) > row.half_extent_m) text += ", centre off view, " + fixed(std::hypot(l.x(), l.y()), 1) + " m away";
    }
    put(panel, text, {6, y}, 0.42, run_colour(r));
  }
  // Scale bar, bottom left: 1 m (2 m or 5 m on wide panels).
  const double bar_m = row.half_extent_m > 20 ? 5.0 : row.half_extent_m > 8 ? 2.0 : 1.0;
  const int bar = static_cast<int>(std::lround(bar_m * scale)), yb = panel.rows - 10;
  cv::line(panel, {8, yb}, {8 + bar, yb}, cv::Scalar(0, 0, 0), 2, cv::LINE_8);
  put(panel, fixed(bar_m, 0) + " m", {12 + bar, yb + 4}, 0.42, kGtColour);
}

}  // namespace

Bgr run_colour(std::size_t i) {
  static constexpr Bgr kColours[] = {{0, 0, 220}, {0, 170, 0}, {200, 0, 200}, {0, 140, 255}, {170, 170, 0}, {40, 80, 140}};
  return kColours[i % (sizeof kColours / sizeof kColours[0])];
}

std::pair<int, int> picture_size(const TrackletPicture& p) {
  const int rows = static_cast<int>(p.rows.size());
  return {picture_width(p), kMargin + legend_height(p) + rows * row_height(p) - (rows > 0 ? kRowGap : 0) + kMargin};
}

std::pair<int, int> panel_origin(const TrackletPicture& p, std::size_t row, std::size_t column) {
  return {kMargin + static_cast<int>(column) * (p.panel_px + kGap),
          kMargin + legend_height(p) + static_cast<int>(row) * row_height(p) + kTitleHeight};
}

std::string render_tracklet_picture(const TrackletPicture& p) {
  if (p.panels_per_row < 1 || p.panel_px < 1) throw std::invalid_argument("render_tracklet_picture: no panels");
  for (const TrackletRow& row : p.rows) {
    if (row.panels.size() > static_cast<std::size_t>(p.panels_per_row) || !(row.half_extent_m > 0))
      throw std::invalid_argument("render_tracklet_picture: a row has more panels than columns or no extent");
    for (const TrackletPanel& tp : row.panels)
      if (tp.points == nullptr || tp.runs.size() != p.runs.size() || tp.points->source.size() != tp.points->num_points())
        throw std::invalid_argument("render_tracklet_picture: a panel without points or with other runs");
  }
  const auto [width, height] = picture_size(p);
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto items = legend_items(p);
  const auto at = legend_layout(p, items);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const int y = kMargin + at[i].first * kLegendLine + 16, x = at[i].second;
    cv::rectangle(img, {x, y - 12}, {x + 14, y + 2}, scalar(items[i].colour), cv::FILLED);
    put(img, items[i].text, {x + 22, y}, 0.5, kGtColour);
  }
  for (std::size_t r = 0; r < p.rows.size(); ++r) {
    const TrackletRow& row = p.rows[r];
    const int top = panel_origin(p, r, 0).second - kTitleHeight;
    put(img, row.title, {kMargin, top + 18}, 0.52, kGtColour);
    int x = kMargin;
    for (std::size_t k = 0; k < row.run_text.size(); ++k) {
      const std::string text = row.run_text[k] + (k + 1 < row.run_text.size() ? "   " : "");
      put(img, text, {x, top + 40}, 0.52, run_colour(k));
      x += text_width(text, 0.52, 1);
    }
    for (std::size_t c = 0; c < row.panels.size(); ++c) {
      const auto [px, py] = panel_origin(p, r, c);
      cv::Mat panel = img(cv::Rect(px, py, p.panel_px, p.panel_px));
      draw_panel(panel, p, row, row.panels[c]);
    }
  }
  return encode_png(img);
}

}  // namespace sot::eval

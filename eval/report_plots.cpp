// PNG plots of the Success and Precision curves (OpenCV drawing; no plotting library needed).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "eval/report.hpp"
#include "src/core/png.hpp"

namespace sot::eval {
namespace {

constexpr int kWidth = 1000, kHeight = 760;
constexpr int kLeft = 100, kRight = 40, kTop = 70, kBottom = 90;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// matplotlib's tab10, as BGR.
const cv::Scalar kColors[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44}, {40, 39, 214}, {189, 103, 148},
                              {75, 86, 140},  {194, 119, 227}, {127, 127, 127}, {34, 189, 188}, {207, 190, 23}};

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, int thickness = 1,
          cv::Scalar color = {30, 30, 30}) {
  cv::putText(img, s, at, kFont, scale, color, thickness, cv::LINE_AA);
}

cv::Size text_size(const std::string& s, double scale, int thickness = 1) {
  int base = 0;
  return cv::getTextSize(s, kFont, scale, thickness, &base);
}

// The x label centred under the plot, the y label turned along its left side.
void axis_labels(cv::Mat& img, const std::string& xlabel, const std::string& ylabel) {
  const int pw = kWidth - kLeft - kRight, ph = kHeight - kTop - kBottom;
  const cv::Size sxl = text_size(xlabel, 0.75);
  text(img, xlabel, {kLeft + pw / 2 - sxl.width / 2, kHeight - 25}, 0.75);
  const cv::Size s = text_size(ylabel, 0.75);  // drawn horizontally, then turned
  cv::Mat label(s.height + 12, s.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
  text(label, ylabel, {2, s.height + 4}, 0.75);
  cv::Mat turned;
  cv::rotate(label, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int y0 = std::max(0, kTop + ph / 2 - turned.rows / 2);
  if (y0 + turned.rows <= kHeight && turned.cols <= kLeft) turned.copyTo(img(cv::Rect(8, y0, turned.cols, turned.rows)));
}

constexpr int kLegendRow = 26;
// The legend box of `labels` (one line of colour k each): its size, and the box drawn at (x0, y0).
cv::Size legend_size(const std::vector<std::string>& labels) {
  int wmax = 0;
  for (const auto& l : labels) wmax = std::max(wmax, text_size(l, 0.6).width);
  return {wmax + 60, kLegendRow * static_cast<int>(labels.size()) + 12};
}
void legend(cv::Mat& img, const std::vector<std::string>& labels, int x0, int y0) {
  const cv::Size size = legend_size(labels);
  cv::rectangle(img, {x0, y0}, {x0 + size.width, y0 + size.height}, {255, 255, 255}, cv::FILLED);
  cv::rectangle(img, {x0, y0}, {x0 + size.width, y0 + size.height}, {150, 150, 150}, 1);
  for (std::size_t k = 0; k < labels.size(); ++k) {
    const int y = y0 + 6 + kLegendRow * static_cast<int>(k) + kLegendRow / 2;
    cv::line(img, {x0 + 10, y}, {x0 + 42, y}, kColors[k % 10], 3, cv::LINE_AA);
    text(img, labels[k], {x0 + 50, y + 7}, 0.6);
  }
}

// A round upper bound for an axis: 1, 2 or 5 times a power of ten, at least `v`.
double nice_ceiling(double v) {
  if (!(v > 0) || !std::isfinite(v)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= v * (1 - 1e-12)) return m * p;
  return 10 * p;
}

std::string tick_of(double v, double step) {
  char buf[32];
  std::snprintf(buf, sizeof buf, step >= 1 ? "%.0f" : step >= 0.1 ? "%.1f" : "%.2f", v);
  return buf;
}

// Ten grid lines and ticks on each axis over [0, xmax] x [0, ymax], and the plot's frame; `px`
// maps a data point to its pixel.
template <class Px>
void grid(cv::Mat& img, const Px& px, double xmax, double ymax) {
  for (int i = 0; i <= 10; ++i) {
    const double x = xmax * i / 10.0, y = ymax * i / 10.0;
    cv::line(img, px(x, 0), px(x, ymax), {225, 225, 225}, 1);
    cv::line(img, px(0, y), px(xmax, y), {225, 225, 225}, 1);
    const std::string xs = tick_of(x, xmax / 10), ys = tick_of(y, ymax / 10);
    const cv::Size sx = text_size(xs, 0.6), sy = text_size(ys, 0.6);
    text(img, xs, px(x, 0) + cv::Point(-sx.width / 2, 28), 0.6);
    text(img, ys, px(0, y) + cv::Point(-sy.width - 10, sy.height / 2), 0.6);
  }
  cv::rectangle(img, px(0, ymax), px(xmax, 0), {60, 60, 60}, 2);
}

}  // namespace

std::string render_curve_png(const std::string& title, bool precision, const std::vector<CurveSeries>& series) {
  cv::Mat img(kHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  const int pw = kWidth - kLeft - kRight, ph = kHeight - kTop - kBottom;
  const double xmax = precision ? 2.0 : 1.0;
  auto px = [&](double x, double y) {
    return cv::Point(kLeft + static_cast<int>(std::lround(x / xmax * pw)), kTop + static_cast<int>(std::lround((1.0 - y) * ph)));
  };
  grid(img, px, xmax, 1.0);
  const cv::Size st = text_size(title, 0.9, 2);
  text(img, title, {kWidth / 2 - st.width / 2, 42}, 0.9, 2);
  axis_labels(img, precision ? "Center error threshold [m]" : "Overlap (3D IoU) threshold",
              precision ? "Precision (fraction of frames)" : "Success (fraction of frames)");
  // Curves.
  const Curve& xs = precision ? error_thresholds() : overlap_thresholds();
  for (std::size_t s = 0; s < series.size(); ++s) {
    const cv::Scalar color = kColors[s % 10];
    for (int i = 0; i + 1 < kNumThresholds; ++i)
      cv::line(img, px(xs[i], series[s].curve[i]), px(xs[i + 1], series[s].curve[i + 1]), color, 2, cv::LINE_AA);
    for (int i = 0; i < kNumThresholds; ++i) cv::circle(img, px(xs[i], series[s].curve[i]), 3, color, cv::FILLED, cv::LINE_AA);
  }
  // Legend: label [AUC], top right for success (curves fall), bottom right for precision (they rise).
  if (!series.empty()) {
    std::vector<std::string> labels;
    for (const auto& s : series) {
      char auc[32];
      std::snprintf(auc, sizeof auc, " [%.2f]", s.auc);
      labels.push_back(s.label + auc);
    }
    const cv::Size size = legend_size(labels);
    legend(img, labels, kLeft + pw - size.width - 12, precision ? kTop + ph - size.height - 12 : kTop + 12);
  }
  return encode_png(img);
}

std::string render_xy_png(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                          const std::vector<XySeries>& series) {
  cv::Mat img(kHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  const int pw = kWidth - kLeft - kRight, ph = kHeight - kTop - kBottom;
  double xmax_data = 1, ymax_data = 0;
  for (const XySeries& s : series) {
    for (double x : s.x)
      if (std::isfinite(x)) xmax_data = std::max(xmax_data, x);
    for (double y : s.y)
      if (std::isfinite(y)) ymax_data = std::max(ymax_data, y);
  }
  const double xmax = nice_ceiling(xmax_data), ymax = nice_ceiling(ymax_data);
  auto px = [&](double x, double y) {
    const double yc = std::clamp(std::isfinite(y) ? y : ymax, 0.0, ymax);
    return cv::Point(kLeft + static_cast<int>(std::lround(x / xmax * pw)), kTop + static_cast<int>(std::lround((1.0 - yc / ymax) * ph)));
  };
  grid(img, px, xmax, ymax);
  const cv::Size st = text_size(title, 0.8, 2);
  text(img, title, {std::max(4, kWidth / 2 - st.width / 2), 42}, 0.8, 2);
  axis_labels(img, xlabel, ylabel);
  for (std::size_t s = 0; s < series.size(); ++s) {
    const cv::Scalar color = kColors[s % 10];
    const XySeries& xy = series[s];
    const std::size_t n = std::min(xy.x.size(), xy.y.size());
    for (std::size_t i = 0; i + 1 < n; ++i) cv::line(img, px(xy.x[i], xy.y[i]), px(xy.x[i + 1], xy.y[i + 1]), color, 2, cv::LINE_AA);
    for (std::size_t i = 0; i < n; ++i) cv::circle(img, px(xy.x[i], xy.y[i]), 3, color, cv::FILLED, cv::LINE_AA);
  }
  if (!series.empty()) {  // legend, top left (the curves rise)
    std::vector<std::string> labels;
    for (const auto& x : series) labels.push_back(x.label);
    legend(img, labels, kLeft + 12, kTop + 12);
  }
  return encode_png(img);
}

}  // namespace sot::eval

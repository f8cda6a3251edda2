#include "src/training/loss_plot.hpp"
#include "src/core/png.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace sot::training {

std::string loss_curve_png(const std::vector<double>& losses, const std::string& title) {
  constexpr int kW = 800, kH = 450, kLeft = 70, kRight = 20, kTop = 40, kBottom = 50;
  cv::Mat img(kH, kW, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar axis(0, 0, 0), raw(200, 170, 120), smooth(160, 60, 0);
  cv::rectangle(img, {kLeft, kTop}, {kW - kRight, kH - kBottom}, axis, 1);
  cv::putText(img, title + ": training loss per step", {kLeft, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.6, axis, 1, cv::LINE_AA);
  const double hi = losses.empty() ? 1.0 : std::max(1e-9, *std::max_element(losses.begin(), losses.end()));
  const auto n = static_cast<double>(std::max<std::size_t>(losses.size(), 2) - 1);
  const auto to_px = [&](std::size_t i, double v) {
    return cv::Point(kLeft + static_cast<int>(std::lround(static_cast<double>(i) / n * (kW - kLeft - kRight))),
                     kH - kBottom - static_cast<int>(std::lround(std::clamp(v / hi, 0.0, 1.0) * (kH - kTop - kBottom))));
  };
  for (std::size_t i = 1; i < losses.size(); ++i) cv::line(img, to_px(i - 1, losses[i - 1]), to_px(i, losses[i]), raw, 1, cv::LINE_AA);
  const std::size_t window = std::max<std::size_t>(1, losses.size() / 20);
  double sum = 0;
  cv::Point last;
  for (std::size_t i = 0; i < losses.size(); ++i) {
    sum += losses[i];
    if (i >= window) sum -= losses[i - window];
    const cv::Point p = to_px(i, sum / static_cast<double>(std::min(i + 1, window)));
    if (i > 0) cv::line(img, last, p, smooth, 2, cv::LINE_AA);
    last = p;
  }
  char label[64];
  std::snprintf(label, sizeof label, "%.4g", hi);
  cv::putText(img, label, {5, kTop + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, axis, 1, cv::LINE_AA);
  cv::putText(img, "0", {kLeft - 15, kH - kBottom}, cv::FONT_HERSHEY_SIMPLEX, 0.45, axis, 1, cv::LINE_AA);
  std::snprintf(label, sizeof label, "step %zu", losses.size());
  cv::putText(img, label, {kW - kRight - 90, kH - kBottom + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45, axis, 1, cv::LINE_AA);
  cv::putText(img, "thin: per step; thick: moving average", {kLeft, kH - 15}, cv::FONT_HERSHEY_SIMPLEX, 0.45, axis, 1, cv::LINE_AA);
  return encode_png(img);
}

}  // namespace sot::training

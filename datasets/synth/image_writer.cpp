// JPEG images of rendered views and overlays of masks and points.
#include "datasets/synth/image_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"

namespace sot::synth {

cv::Mat3b shade_view(const RenderedView& view, const ImageOptions& options) {
  if (view.color.empty() || view.shade.empty() || view.color.size() != view.depth.size())
    throw std::invalid_argument("shade_view: the view was rendered without appearance");
  const cv::Vec3f fog(228.0f, 222.0f, 214.0f);
  // Fog factor per 0.25 m of depth up to 2 km, so the per-pixel exp() becomes a lookup.
  std::vector<float> keep(8001);
  for (std::size_t i = 0; i < keep.size(); ++i) keep[i] = static_cast<float>(std::exp(-0.25 * static_cast<double>(i) / options.fog_distance_m));
  cv::Mat3b out(view.color.size());
  for (int y = 0; y < out.rows; ++y) {
    const cv::Vec3b* c = view.color.ptr<cv::Vec3b>(y);
    const std::uint8_t* s = view.shade.ptr<std::uint8_t>(y);
    const float* d = view.depth.ptr<float>(y);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < out.cols; ++x) {
      if (d[x] <= 0.0f) {  // sky
        o[x] = c[x];
        continue;
      }
      const float k = keep[std::min<std::size_t>(keep.size() - 1, static_cast<std::size_t>(d[x] * 4.0f))];
      const float lit = s[x] / 255.0f;
      for (int ch = 0; ch < 3; ++ch)
        o[x][ch] = cv::saturate_cast<std::uint8_t>(k * lit * c[x][ch] + (1.0f - k) * fog[ch]);
    }
  }
  return out;
}

void write_image(const std::string& path, const cv::Mat3b& image, const ImageOptions& options) {
  const std::size_t dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  std::vector<int> params;
  if (ext == ".jpg" || ext == ".jpeg") {
    params = {cv::IMWRITE_JPEG_QUALITY, std::clamp(options.jpeg_quality, 0, 100)};
  } else if (ext != ".png") {
    throw InputError(path, "", "unknown image extension \"" + ext + "\" (expected .jpg, .jpeg or .png)");
  }
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(ext, image, bytes, params)) throw InputError(path, "", "image encoding failed");
  write_file_atomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

void write_view_jpeg(const std::string& path, const RenderedView& view, const ImageOptions& options) {
  write_image(path, shade_view(view, options), options);
}

cv::Scalar class_color(const std::string& label) {
  static const std::pair<const char*, cv::Scalar> colors[] = {
      {"car", {255, 128, 0}},       {"truck", {0, 128, 255}},     {"trailer", {0, 200, 200}},
      {"bus", {255, 0, 255}},       {"construction_vehicle", {0, 90, 160}}, {"bicycle", {255, 255, 0}},
      {"motorcycle", {200, 0, 120}}, {"pedestrian", {0, 0, 255}}, {"traffic_cone", {0, 165, 255}},
      {"barrier", {160, 160, 160}}};
  for (const auto& [name, c] : colors)
    if (label == name) return c;
  return {255, 255, 255};
}

cv::Mat3b draw_overlay(const cv::Mat3b& image, const masks::MaskFile& masks, const std::vector<OverlayPoint>& points) {
  cv::Mat3b out = image.clone();
  // Lowest score first, so the best masks end on top.
  for (auto it = masks.instances.rbegin(); it != masks.instances.rend(); ++it) {
    if (it->rle.height != image.rows || it->rle.width != image.cols)
      throw std::invalid_argument("draw_overlay: a mask's size differs from the image size");
    const cv::Mat1b m = masks::decode(it->rle);
    const cv::Scalar color = class_color(it->label);
    cv::Mat3b tint(out.size(), cv::Vec3b(static_cast<std::uint8_t>(color[0]), static_cast<std::uint8_t>(color[1]),
                                         static_cast<std::uint8_t>(color[2])));
    cv::Mat3b blended;
    cv::addWeighted(out, 0.7, tint, 0.3, 0.0, blended);
    blended.copyTo(out, m);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(m, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(out, contours, -1, color, 2);
    char text[64];
    std::snprintf(text, sizeof text, "%s %.2f", it->label.c_str(), static_cast<double>(it->score));
    const cv::Point at(static_cast<int>(it->box_xyxy[0]), std::max(12, static_cast<int>(it->box_xyxy[1]) - 4));
    cv::putText(out, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
    cv::putText(out, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, color, 1, cv::LINE_AA);
  }
  for (const OverlayPoint& p : points) cv::circle(out, p.pixel, p.radius, p.color, cv::FILLED, cv::LINE_AA);
  return out;
}

}  // namespace sot::synth

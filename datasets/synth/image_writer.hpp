#pragma once
// Camera images a person can look at: the rendered view shaded (colour x shade, distance fog, sky
// gradient) and written as JPEG; and an overlay of mask outlines, labels and points for checking
// masks and virtual cues by eye.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "datasets/synth/camera_view.hpp"
#include "src/masks/mask_file.hpp"

namespace sot::synth {

struct ImageOptions {
  int jpeg_quality = 90;           ///< cv::IMWRITE_JPEG_QUALITY, 0..100
  double fog_distance_m = 300.0;   ///< distance at which 63% of a surface's colour is fog [m]
};

/// The BGR image of a view rendered with appearance (RenderOptions::appearance); throws
/// std::invalid_argument when the view has no colour.
cv::Mat3b shade_view(const RenderedView& view, const ImageOptions& options = {});

/// Encodes an image by the path's extension (.jpg/.jpeg with the options' quality, .png) and writes it
/// atomically. Throws InputError when the image cannot be encoded or written.
void write_image(const std::string& path, const cv::Mat3b& image, const ImageOptions& options = {});

/// Shaded JPEG of a view (shade_view + write_image).
void write_view_jpeg(const std::string& path, const RenderedView& view, const ImageOptions& options = {});

struct OverlayPoint {
  cv::Point2f pixel;                 ///< image position [px]
  cv::Scalar color{0, 255, 255};     ///< BGR
  int radius = 2;                    ///< [px]
};

/// A copy of `image` with each mask's outline in a colour of its class, a light tint inside, its
/// label and score at the top-left of its box, and the points drawn on top.
cv::Mat3b draw_overlay(const cv::Mat3b& image, const masks::MaskFile& masks, const std::vector<OverlayPoint>& points = {});

/// BGR colour used for a nuImages class in overlays.
cv::Scalar class_color(const std::string& label);

}  // namespace sot::synth

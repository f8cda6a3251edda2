#pragma once
// Rendering a WorldSnapshot into one camera: the per-pixel object id and depth (a z-buffered
// rasterisation of the primitives), from which the simulated segmentor, the visibility levels and
// the JPEG image are made.
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "datasets/synth/shapes.hpp"

namespace sot::synth {

struct CameraModel {
  Eigen::Matrix3d intrinsic;   ///< 3x3 K of the undistorted image
  Transform cam2global;        ///< camera frame (x right, y down, z forward) -> global, at the camera timestamp
  int width = 1600, height = 900;
};

struct RenderedView {
  cv::Mat1i object;      ///< agent id (Primitive::object) per pixel; -1 = static world or sky
  cv::Mat1f depth;       ///< camera-frame z of the visible surface [m]; 0 = sky
  cv::Mat1b shade;       ///< 0..255 Lambert-like shade of the visible surface (for the JPEG)
  cv::Mat3b color;       ///< BGR colour of the visible surface (for the JPEG)
  /// Per agent id: visible pixels and pixels it would cover without occluders (for visibility levels).
  std::vector<std::int64_t> visible_pixels, unoccluded_pixels;
};

/// Renders the snapshot; `num_objects` is the number of agent ids in use (ids 0..num_objects-1).
RenderedView render_view(const CameraModel& camera, const WorldSnapshot& world, int num_objects);

}  // namespace sot::synth

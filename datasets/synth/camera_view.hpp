#pragma once
// Rendering a WorldSnapshot into one camera: the per-pixel object id and depth (a z-buffered
// rasterisation of the primitives), from which the simulated segmentor, the visibility levels and
// the JPEG image are made.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "datasets/synth/shapes.hpp"

namespace sot::synth {

/// The generator's pinhole camera, placed in the global frame at the camera timestamp: what the
/// renderer draws with. (The chain from a Frame's lidar to a camera's pixels, which the cues use, is
/// contracts::CameraModel.)
struct RenderCamera {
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
  /// Per agent id: tight box of its visible pixels (empty when none are visible).
  std::vector<cv::Rect> visible_box;
  /// Inverse camera-frame depth of the ground plane at the centre of pixel (x, y):
  /// 1 / z = g[0] * (x + 0.5) + g[1] * (y + 0.5) + g[2]; <= 0 where the pixel's ray misses the ground.
  std::array<double, 3> ground_inverse_depth{0.0, 0.0, 0.0};
  /// True where the visible surface is a static primitive (not ground, sky or an agent).
  bool is_static_structure(int x, int y) const;
};

/// What render_view fills. Pixel (x, y) is sampled at its centre (x + 0.5, y + 0.5), so a point
/// projecting to (u, v) lies in pixel (floor(u), floor(v)).
struct RenderOptions {
  bool appearance = true;  ///< fill shade and color (only the JPEG needs them; masks use object and depth)
  double near_plane = 0.1;  ///< near clipping plane [m]
};

/// Renders the snapshot; `num_objects` is the number of agent ids in use (ids 0..num_objects-1).
/// Every primitive must have object in -1..num_objects-1 (std::invalid_argument otherwise).
RenderedView render_view(const RenderCamera& camera, const WorldSnapshot& world, int num_objects);
RenderedView render_view(const RenderCamera& camera, const WorldSnapshot& world, int num_objects, const RenderOptions& options);
/// The same into an existing view, reusing its buffers (no allocation after the first call of a size).
void render_view_into(const RenderCamera& camera, const WorldSnapshot& world, int num_objects, const RenderOptions& options,
                      RenderedView& view);

}  // namespace sot::synth

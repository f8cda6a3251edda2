#pragma once
// Projection of the raw scan into one camera (paper Eq. 1-2, PROTOCOL.md section 5) with the
// camera model of the contracts (src/contracts/camera_model.hpp): the scan points that land in
// the image, with their pixel and depth.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "src/contracts/camera_model.hpp"

namespace sot::cues {

/// A scan point that lands in the image.
struct ProjectedPoint {
  int index = 0;       ///< column of the scan
  int px = 0, py = 0;  ///< its pixel: (floor u, floor v)
  float depth = 0;     ///< camera depth [m]
};

struct ProjectionOptions {
  double min_depth_m = 0.0;  ///< keep depth > this
  int margin_px = 0;         ///< keep margin <= u < width - margin and margin <= v < height - margin
};

/// The points of `lidar_xyz` (3 x N, lidar frame) in front of the camera and inside the image, in
/// scan order.
std::vector<ProjectedPoint> project_points(const Eigen::Matrix3Xd& lidar_xyz, const contracts::CameraModel& camera,
                                           const ProjectionOptions& options = {});

}  // namespace sot::cues

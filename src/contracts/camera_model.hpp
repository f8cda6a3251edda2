#pragma once
// The camera model of a Frame's camera (paper Eq. 1-6, PROTOCOL.md section 5): the chain lidar ->
// ego at the LiDAR time -> global -> ego at the camera time -> camera -> pixels, and its inverse,
// which lifts a pixel with a depth back to the lidar frame. The cue generator projects and lifts
// with it, the oracle masks draw boxes with it, and render-cues draws points with it.
#include <Eigen/Core>

#include "src/contracts/frame.hpp"
#include "src/core/transform.hpp"

namespace sot::contracts {

/// Everything needed to go between the lidar frame and the pixels of one camera image.
struct CameraModel {
  Transform lidar2cam = Transform::Identity();  ///< the full chain of the frame and the camera
  Eigen::Matrix3d intrinsic = Eigen::Matrix3d::Identity();  ///< at the image size below
  int width = 0, height = 0;                    ///< [px]

  /// The chain camera^-1 * ego2global(camera)^-1 * ego2global(lidar) * lidar2ego of `frame`, with
  /// the camera's intrinsics scaled to an image of width x height (the masks' size; 0 = the
  /// camera's own size): rows 0 and 1 of K times width / camera width and height / camera height.
  static CameraModel of(const Frame& frame, const CameraView& camera, int width = 0, int height = 0);

  /// Pixel coordinates (u, v) and camera depth of a lidar-frame point (depth <= 0: behind).
  Eigen::Vector3d project(const Eigen::Vector3d& lidar_xyz) const;
  /// The lidar-frame point seen at pixel coordinates (u, v) with camera depth `depth`.
  Eigen::Vector3d lift(double u, double v, double depth) const;

  /// lift() with the inverses computed once (for many pixels of one camera).
  struct Lifter {
    explicit Lifter(const CameraModel& camera);
    Eigen::Vector3d operator()(double u, double v, double depth) const;
    Eigen::Matrix3d intrinsic_inverse;
    Transform cam2lidar;
  };
};

}  // namespace sot::contracts

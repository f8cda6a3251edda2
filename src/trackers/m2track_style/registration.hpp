#pragma once
// The relative rigid motion of the target between two frames, (dx, dy, dz, dyaw) with the yaw
// about z only: robust point-to-point ICP solved by Gauss-Newton on those four parameters, with a
// Geman-McClure kernel whose scale shrinks over the iterations, started from the motion prior.
// Correspondences are nearest neighbours within a radius (VoxelIndex). Deterministic; never NaN
// (a step that is not finite stops the iterations and keeps the last finite motion).
#include <Eigen/Core>

#include "src/trackers/m2track_style/voxel_index.hpp"

namespace sot::trackers::m2track {

/// p' = Rz(yaw) p + t.
struct Motion {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();  ///< translation [m]
  double yaw = 0;                               ///< rotation about +z [rad]

  Eigen::Vector3d apply(const Eigen::Vector3d& p) const;
  bool finite() const;
};

struct RegistrationSettings {
  int iterations = 12;            ///< Gauss-Newton steps
  double max_distance = 1.0;      ///< correspondence radius of the first step [m]
  double min_distance = 0.25;     ///< correspondence radius of the last step [m] (linear in between)
  double kernel_scale = 1.0;      ///< Geman-McClure scale of the first step [m] (shrinks with the radius)
  bool estimate_yaw = true;       ///< false: yaw stays at the initial value
  bool estimate_z = false;        ///< false: dz stays at the initial value
  double prior_stiffness_xy = 2.0;   ///< penalty on leaving the initial motion, per m^2 (kernel-weight units)
  double prior_stiffness_z = 2.0;    ///< [1/m^2]
  double prior_stiffness_yaw = 8.0;  ///< [1/rad^2]
  double max_yaw_step = 0.2;      ///< largest yaw change per step [rad]
  double converged_step = 1e-4;   ///< stop when a step moves less than this [m or rad]
};

/// The coarse search that starts the registration (ICP's basin is about its first radius, less
/// than a car moves in half a second): translations prior + (i dx, j dy), i, j integers, |i dx| <=
/// range_x along the box length and |j dy| <= range_y across, scored on `points` evenly strided
/// source points; the best-scoring one (the one nearest the prior among equal scores) starts the ICP.
struct CoarseSearch {
  double range_x = 2.5;  ///< [m]
  double range_y = 0.5;  ///< [m]
  double step = 0.5;     ///< [m] (0: no coarse search)
  int points = 32;
};

struct RegistrationResult {
  Motion motion;
  int iterations = 0;
  int inliers = 0;        ///< source points with a correspondence within min_distance at the end
  double mean_cost = 0;   ///< mean Geman-McClure cost per source point at the end (0..1 each)
};

/// Registers `source` (3 x N, frame t-1 target points) onto `target` (indexed frame t points).
RegistrationResult register_points(const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target,
                                   const VoxelIndex& target_index, const Motion& initial,
                                   const RegistrationSettings& settings);

/// The best start of the coarse search (the prior when the search is off or nothing scores).
Motion coarse_start(const Eigen::Matrix3Xd& source, const VoxelIndex& target_index, const Motion& prior,
                    const CoarseSearch& search);

/// The same fit measure for a given motion (no iterations): used by the static / moving decision.
RegistrationResult score_motion(const Eigen::Matrix3Xd& source, const VoxelIndex& target_index, const Motion& motion,
                                const RegistrationSettings& settings);

}  // namespace sot::trackers::m2track

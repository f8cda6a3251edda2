#pragma once
// The LIDAR_TOP simulator: a rotating 32-ring head (HDL-32E of the real rig) ray-cast against the
// ground plane, the static world, the agents and the ego's own roof. As in real nuScenes scans,
// every ray is stored: rays without a return become the sensor origin at firing time, and hits on
// the ego body points within 1 m of the sensor. Points are written in the sensor frame at the scan
// timestamp (the end of the sweep), compensated for the ego motion during the sweep.
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "datasets/synth/config.hpp"
#include "datasets/synth/rig.hpp"
#include "datasets/synth/shapes.hpp"
#include "datasets/synth/world.hpp"
#include "src/core/point_cloud.hpp"

namespace sot::synth {

class LidarSimulator {
 public:
  LidarSimulator(const LidarParams& params, const Rig& rig);

  /// Ring elevation [rad] (ring 0 lowest).
  double elevation(int ring) const { return elevations_[ring]; }
  /// Azimuth of firing `step` in the sensor frame [rad].
  double azimuth(int step) const;
  int rings() const { return params_.rings; }
  int steps() const { return params_.azimuth_steps; }

  /// One scan ending at time t. ego_pose(t) gives ego -> global; `world` holds the primitives at
  /// time t (agents do not move during the sweep); `ground` gives the ground material (may be null).
  /// Points are ordered firing by firing (all rings of step 0, then step 1, ...), xyz rounded to
  /// float32 as in the file. Deterministic in `seed`.
  PointCloud scan(const WorldSnapshot& world, const std::function<Transform(double)>& ego_pose, double t,
                  const GroundMap* ground, std::uint64_t seed) const;

  /// sensor -> ego of the rig (as written to calibrated_sensor).
  const Transform& lidar2ego() const { return lidar2ego_; }

 private:
  LidarParams params_;
  Transform lidar2ego_;
  std::vector<double> elevations_;
  std::vector<Eigen::Vector3d> dirs_;       ///< per ray (step-major): unit direction in the sensor frame
  std::vector<float> body_t_;               ///< per ray: distance to the ego body, < 0 = none
  std::vector<float> body_refl_, body_cos_; ///< per ray: reflectivity and |cos incidence| of the body hit
};

}  // namespace sot::synth

#pragma once
// Motion models of the agents beyond "a path and a speed profile":
//  - LateralProfile: a vehicle's sideways offset from its lane centre as a function of arc length
//    (smooth wander inside the lane, lane changes, pulling out of a parking lane), so heading
//    follows the motion and a stopped vehicle cannot move sideways;
//  - a correlated random walk in a path's Frenet frame (along s, across l) for pedestrians and
//    cyclists: heading and speed wander, pauses, turning back, staying within a band (sidewalk,
//    crosswalk, cycle edge), under speed / acceleration / turn-rate / curvature limits;
//  - Trajectory: poses sampled in time (what the random walk produces), linearly interpolated.
#include <vector>

#include "datasets/synth/path.hpp"
#include "datasets/synth/random.hpp"

namespace sot::synth {

/// Poses sampled every dt from t0; interpolated in between, held before the first / after the last.
class Trajectory {
 public:
  Trajectory() = default;
  Trajectory(double t0, double dt, std::vector<Pose2> poses) : t0_(t0), dt_(dt), poses_(std::move(poses)) {}
  bool empty() const { return poses_.empty(); }
  Pose2 at(double t) const;
  double t0() const { return t0_; }
  double dt() const { return dt_; }
  const std::vector<Pose2>& poses() const { return poses_; }

 private:
  double t0_ = 0.0, dt_ = 0.1;
  std::vector<Pose2> poses_;
};

/// Sideways offset d(s) [m] (positive = left of the path) and its slope, analytic in s: a sum of
/// sinusoids (wander) plus smooth cosine steps (lane changes, pulling out).
class LateralProfile {
 public:
  /// Wander of standard deviation `sd` [m] with wavelengths 40-140 m (curvature stays tiny).
  void add_wander(Rng& rng, double sd);
  /// A smooth step by `delta` [m] over [s_start, s_start + length].
  void add_step(double s_start, double length, double delta);
  /// A constant offset [m].
  void add_offset(double d) { offset_ += d; }
  bool empty() const { return waves_.empty() && steps_.empty() && offset_ == 0.0; }
  double at(double s) const;
  double slope(double s) const;  ///< dd/ds

 private:
  struct Wave {
    double amplitude, wavenumber, phase;
  };
  struct Step {
    double s0, length, delta;
  };
  std::vector<Wave> waves_;
  std::vector<Step> steps_;
  double offset_ = 0.0;
};

/// Parameters of the correlated random walk (all SI units; angles in radians).
struct WalkParams {
  double preferred_speed = 1.3;   ///< [m/s]
  double speed_sd = 0.15;         ///< wander of the speed around the preferred one [m/s]
  double max_speed = 2.2;         ///< [m/s]
  double max_accel = 1.0;         ///< [m/s^2]
  double max_turn_rate = 2.0;     ///< [rad/s]
  double max_curvature = 0.0;     ///< [1/m]; > 0: turn rate also <= curvature x speed (cyclists)
  double heading_sd = 0.4;        ///< heading noise [rad / sqrt(s)]
  double band_lo = -1.0, band_hi = 1.0;  ///< walkable band across the path (l) [m]
  double pause_rate = 0.0;        ///< [1/s]; pauses last 1-6 s
  double turn_back_rate = 0.0;    ///< [1/s]
  bool stop_at_end = false;       ///< stand still on reaching either end of the path (crosswalks)
};

/// The walker's state in the path's Frenet frame.
struct FrenetState {
  double s = 0.0, l = 0.0, phi = 0.0;  ///< along, across [m]; heading relative to the path [rad]
};

/// Simulates the walk every 0.1 s over [t_begin, t_end]; the walker stands at `start` until
/// t_go, then walks. Deterministic in rng.
std::vector<FrenetState> random_walk(const FrenetState& start, double path_length, double t_begin, double t_end, double t_go,
                                     const WalkParams& params, Rng& rng);
/// The walk as global poses along `path`, shifted across by `l_shift` (companions of a group).
Trajectory to_trajectory(const Polyline& path, const std::vector<FrenetState>& walk, double t_begin, double l_shift = 0.0);

}  // namespace sot::synth

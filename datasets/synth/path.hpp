#pragma once
// 2D paths of the generated world: polylines with arc length (roads, lanes, sidewalks, agents'
// routes), a builder of straight and circular pieces, and motion along a path in time.
#include <algorithm>
#include <vector>

#include <Eigen/Core>

namespace sot::synth {

struct Pose2 {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double heading = 0.0;  ///< [rad], counter-clockwise from +x
};

class Polyline {
 public:
  Polyline() = default;
  explicit Polyline(std::vector<Eigen::Vector2d> points);

  double length() const { return s_.empty() ? 0.0 : s_.back(); }
  const std::vector<Eigen::Vector2d>& points() const { return pts_; }
  /// Pose at arc length s; beyond either end the path is extended along its end tangent.
  Pose2 at(double s) const;
  /// The same position with the heading of the chord from s - 0.5 m to s + 0.5 m: continuous in s
  /// (no jumps at vertices), for poses offset sideways from the path.
  Pose2 at_smooth(double s) const;
  /// The curve shifted sideways by `left` metres (negative = to the right).
  Polyline offset(double left) const;
  /// Shortest distance from q to the polyline [m].
  double distance(const Eigen::Vector2d& q) const;
  /// Smallest radius of curvature over [s0, s1], estimated from heading changes [m] (inf when straight).
  double min_radius(double s0, double s1) const;

 private:
  std::vector<Eigen::Vector2d> pts_;
  std::vector<double> s_;
};

/// Builds a polyline from a start pose and straight / circular pieces (sampled every <= 1 m).
class PathBuilder {
 public:
  explicit PathBuilder(const Pose2& start);
  PathBuilder& straight(double length);
  /// Circular arc of the given radius; angle > 0 turns left [rad].
  PathBuilder& arc(double radius, double angle);
  const Pose2& pose() const { return pose_; }
  double length() const { return length_; }
  Polyline build() const { return Polyline(points_); }

 private:
  Pose2 pose_;
  double length_ = 0.0;
  std::vector<Eigen::Vector2d> points_;
};

/// Arc length along a path as a function of time, from a speed profile, sampled every dt.
class Motion {
 public:
  Motion() = default;
  /// Standing still at arc length s0.
  static Motion still(double s0);
  /// Integrates speed(t) [m/s] from t0 to t1 with s(t0) = s0; the speed is clamped at >= 0.
  template <class SpeedFn>
  static Motion integrate(double s0, double t0, double t1, double dt, SpeedFn&& speed) {
    Motion m;
    m.t0_ = t0;
    m.dt_ = dt;
    const int n = static_cast<int>((t1 - t0) / dt) + 2;
    m.s_.resize(n);
    m.s_[0] = s0;
    double v_prev = std::max(0.0, speed(t0, s0));
    for (int i = 1; i < n; ++i) {
      const double t = t0 + i * dt;
      const double v = std::max(0.0, speed(t, m.s_[i - 1] + v_prev * dt));
      m.s_[i] = m.s_[i - 1] + 0.5 * (v + v_prev) * dt;
      v_prev = v;
    }
    return m;
  }
  /// Arc length at time t (held constant outside the sampled span).
  double s(double t) const;
  /// Speed at time t, a central difference over +-0.25 s [m/s].
  double speed(double t) const { return (s(t + 0.25) - s(t - 0.25)) / 0.5; }

 private:
  double t0_ = 0.0, dt_ = 1.0;
  std::vector<double> s_;
};

/// A piecewise-linear speed profile over time: knots (t [s], v [m/s]).
struct SpeedProfile {
  std::vector<std::pair<double, double>> knots;
  double operator()(double t) const;
};

}  // namespace sot::synth

#include "datasets/synth/agent_motion.hpp"

#include <algorithm>
#include <cmath>

#include "src/core/transform.hpp"

namespace sot::synth {

Pose2 Trajectory::at(double t) const {
  if (poses_.empty()) return {};
  const double u = (t - t0_) / dt_;
  if (u <= 0.0) return poses_.front();
  const auto i = static_cast<std::size_t>(u);
  if (i + 1 >= poses_.size()) return poses_.back();
  const double f = u - static_cast<double>(i);
  const Pose2& a = poses_[i];
  const Pose2& b = poses_[i + 1];
  Pose2 p;
  p.position = a.position + f * (b.position - a.position);
  p.heading = wrap_angle(a.heading + f * wrap_angle(b.heading - a.heading));
  return p;
}

void LateralProfile::add_wander(Rng& rng, double sd) {
  // Three sinusoids of equal amplitude: variance 3 a^2 / 2 = sd^2.
  const double a = sd * std::sqrt(2.0 / 3.0);
  for (int k = 0; k < 3; ++k)
    waves_.push_back({a, 2.0 * M_PI / rng.uniform(40.0, 140.0), rng.uniform(0.0, 2.0 * M_PI)});
}

void LateralProfile::add_step(double s_start, double length, double delta) { steps_.push_back({s_start, std::max(1.0, length), delta}); }

double LateralProfile::at(double s) const {
  double d = offset_;
  for (const Wave& w : waves_) d += w.amplitude * std::sin(w.wavenumber * s + w.phase);
  for (const Step& st : steps_) {
    const double u = std::clamp((s - st.s0) / st.length, 0.0, 1.0);
    d += st.delta * 0.5 * (1.0 - std::cos(M_PI * u));
  }
  return d;
}

double LateralProfile::slope(double s) const {
  double g = 0.0;
  for (const Wave& w : waves_) g += w.amplitude * w.wavenumber * std::cos(w.wavenumber * s + w.phase);
  for (const Step& st : steps_) {
    const double u = (s - st.s0) / st.length;
    if (u > 0.0 && u < 1.0) g += st.delta * 0.5 * M_PI / st.length * std::sin(M_PI * u);
  }
  return g;
}

std::vector<FrenetState> random_walk(const FrenetState& start, double path_length, double t_begin, double t_end, double t_go,
                                     const WalkParams& P, Rng& rng) {
  constexpr double dt = 0.1;
  const int n = static_cast<int>((t_end - t_begin) / dt) + 2;
  std::vector<FrenetState> out;
  out.reserve(static_cast<std::size_t>(n));
  FrenetState st = start;
  double phi_star = std::cos(start.phi) >= 0.0 ? 0.0 : M_PI;  // walking direction along the path
  double v = 0.0, wander = 0.0, pause_until = -1e9;
  bool stopped = false;
  const double centre = 0.5 * (P.band_lo + P.band_hi), half = std::max(0.2, 0.5 * (P.band_hi - P.band_lo));
  const double sqrt_dt = std::sqrt(dt);
  for (int i = 0; i < n; ++i) {
    const double t = t_begin + i * dt;
    out.push_back(st);
    if (t < t_go) continue;
    if (!stopped && P.pause_rate > 0 && rng.chance(P.pause_rate * dt)) pause_until = t + rng.uniform(1.0, 6.0);
    if (!stopped && P.turn_back_rate > 0 && rng.chance(P.turn_back_rate * dt)) phi_star = wrap_angle(phi_star + M_PI);
    const double dir = std::cos(phi_star) >= 0.0 ? 1.0 : -1.0;
    const bool paused = stopped || t < pause_until;
    // Heading: pulled towards the walking direction, steered back into the band, plus noise;
    // a turn back is a steady turn at 80% of the turn-rate limit.
    const double to_go = wrap_angle(phi_star - st.phi);
    const bool turning = std::abs(to_go) > 1.2;
    double rate_limit = P.max_turn_rate;
    if (P.max_curvature > 0.0) rate_limit = std::min(rate_limit, P.max_curvature * v);
    double dphi;
    if (turning) {
      dphi = (to_go > 0 ? 1.0 : -1.0) * 0.8 * rate_limit * dt;
    } else {
      const double desired = phi_star + dir * std::atan(0.6 * (centre - st.l) / half);
      dphi = -1.0 * wrap_angle(st.phi - desired) * dt + P.heading_sd * sqrt_dt * rng.normal();
      if (paused) dphi *= 0.3;  // standing people shuffle a little
    }
    dphi = std::clamp(dphi, -rate_limit * dt, rate_limit * dt);
    st.phi = wrap_angle(st.phi + dphi);
    // Speed: an Ornstein-Uhlenbeck wander (3 s) around the preferred speed; slow in turns; zero when paused.
    wander += -wander / 3.0 * dt + P.speed_sd * std::sqrt(2.0 / 3.0) * sqrt_dt * rng.normal();
    double target = paused ? 0.0 : std::clamp(P.preferred_speed + wander, 0.2, P.max_speed);
    if (turning) target = std::min(target, 0.5);
    if (P.stop_at_end) {  // brake to stand at the end of the path (the far curb, or the near one after turning back)
      const double remaining = dir > 0 ? path_length - st.s : st.s;
      if (remaining < v * v / (2.0 * 0.8 * P.max_accel) + 0.15) target = 0.0;
      if (remaining < 0.5 && v < 0.05) stopped = true;
    }
    v += std::clamp((target - v) * dt / 0.8, -P.max_accel * dt, P.max_accel * dt);
    st.s += v * std::cos(st.phi) * dt;
    st.l += v * std::sin(st.phi) * dt;
  }
  return out;
}

Trajectory to_trajectory(const Polyline& path, const std::vector<FrenetState>& walk, double t_begin, double l_shift) {
  std::vector<Pose2> poses;
  poses.reserve(walk.size());
  for (const FrenetState& st : walk) {
    const Pose2 base = path.at_smooth(st.s);
    Pose2 p;
    p.position = base.position + (st.l + l_shift) * Eigen::Vector2d(-std::sin(base.heading), std::cos(base.heading));
    p.heading = wrap_angle(base.heading + st.phi);
    poses.push_back(p);
  }
  return Trajectory(t_begin, 0.1, std::move(poses));
}

}  // namespace sot::synth

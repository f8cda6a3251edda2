#include "src/trackers/kalman/kalman_tracker.hpp"

#include <cmath>
#include <numbers>

namespace sot::trackers {

const params::Schema<KalmanParams>& kalman_params_schema() {
  using params::Range;
  static const params::Schema<KalmanParams> schema = [] {
    params::Schema<KalmanParams> s;
    s.field("prior_speed_mps", &KalmanParams::prior_speed_mps, "m/s",
            "initial speed along the first box's heading (the only motion in the protocol mode)", Range::between(-100, 100))
        .field("prior_speed_sigma_mps", &KalmanParams::prior_speed_sigma_mps, "m/s", "standard deviation of the initial velocity",
               Range::between(0, 100))
        .field("accel_sigma_mps2", &KalmanParams::accel_sigma_mps2, "m/s^2", "process noise: white acceleration in x and y",
               Range::between(0, 100))
        .field("vertical_accel_sigma_mps2", &KalmanParams::vertical_accel_sigma_mps2, "m/s^2", "process noise of z",
               Range::between(0, 100))
        .field("yaw_accel_sigma_radps2", &KalmanParams::yaw_accel_sigma_radps2, "rad/s^2", "process noise of yaw",
               Range::between(0, 100))
        .field("position_sigma_m", &KalmanParams::position_sigma_m, "m", "measurement noise of a reference box's centre",
               Range::between(1e-6, 100))
        .field("yaw_sigma_rad", &KalmanParams::yaw_sigma_rad, "rad", "measurement noise of a reference box's yaw",
               Range::between(1e-6, 10))
        .field("default_dt_s", &KalmanParams::default_dt_s, "s", "frame interval used when timestamps do not increase",
               Range::between(1e-3, 10));
    return s;
  }();
  return schema;
}

// Constant velocity, white acceleration of standard deviation s:
// F = [1 dt; 0 1], Q = s^2 [dt^3/3 dt^2/2; dt^2/2 dt].
void KalmanTracker::Axis::predict(double dt, double accel_sigma) {
  const double q = accel_sigma * accel_sigma;
  p += v * dt;
  const double n00 = c00 + 2 * dt * c01 + dt * dt * c11 + q * dt * dt * dt / 3;
  const double n01 = c01 + dt * c11 + q * dt * dt / 2;
  const double n11 = c11 + q * dt;
  c00 = n00;
  c01 = n01;
  c11 = n11;
}

// Measurement of the position only: H = [1 0], R = sigma^2.
void KalmanTracker::Axis::update(double innovation, double sigma) {
  const double s = c00 + sigma * sigma;
  const double k0 = c00 / s, k1 = c01 / s;
  p += k0 * innovation;
  v += k1 * innovation;
  const double n00 = (1 - k0) * c00;
  const double n01 = (1 - k0) * c01;
  const double n11 = c11 - k1 * c01;
  c00 = n00;
  c01 = n01;
  c11 = n11;
}

namespace {

double wrap_angle(double a) { return std::remainder(a, 2 * std::numbers::pi); }

}  // namespace

void KalmanTracker::init(const contracts::Frame& frame, const contracts::FirstBox& first) {
  first_ = first.box;
  last_timestamp_ = frame.timestamp;
  const double yaw = first.box.yaw();
  const double pos_var = params_.position_sigma_m * params_.position_sigma_m;
  const double vel_var = params_.prior_speed_sigma_mps * params_.prior_speed_sigma_mps;
  const std::array<double, 4> p{first.box.center.x(), first.box.center.y(), first.box.center.z(), yaw};
  const std::array<double, 4> v{params_.prior_speed_mps * std::cos(yaw), params_.prior_speed_mps * std::sin(yaw), 0.0, 0.0};
  for (std::size_t i = 0; i < 4; ++i) {
    axes_[i] = Axis{p[i], v[i], i == 3 ? params_.yaw_sigma_rad * params_.yaw_sigma_rad : pos_var, 0.0, vel_var};
  }
}

TrackOutput KalmanTracker::track(const contracts::Frame& frame, const Box& reference) {
  // The reference box is the measurement of frame t-1 (where the state is).
  const std::array<double, 4> z{reference.center.x(), reference.center.y(), reference.center.z(), reference.yaw()};
  for (std::size_t i = 0; i < 4; ++i) {
    const double innovation = i == 3 ? wrap_angle(z[i] - axes_[i].p) : z[i] - axes_[i].p;
    axes_[i].update(innovation, i == 3 ? params_.yaw_sigma_rad : params_.position_sigma_m);
  }
  double dt = static_cast<double>(frame.timestamp - last_timestamp_) * 1e-6;
  if (!(dt > 0)) dt = params_.default_dt_s;
  last_timestamp_ = frame.timestamp;
  const std::array<double, 4> sigma{params_.accel_sigma_mps2, params_.accel_sigma_mps2, params_.vertical_accel_sigma_mps2,
                                    params_.yaw_accel_sigma_radps2};
  for (std::size_t i = 0; i < 4; ++i) axes_[i].predict(dt, sigma[i]);
  axes_[3].p = wrap_angle(axes_[3].p);
  TrackOutput out;
  out.box = Box::from_yaw(Eigen::Vector3d(axes_[0].p, axes_[1].p, axes_[2].p), first_.wlh, axes_[3].p);
  out.fallback = true;  // a motion prior is all it has
  out.points_used = 0;
  return out;
}

}  // namespace sot::trackers

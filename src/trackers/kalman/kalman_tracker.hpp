#pragma once
// `kalman`: a constant-velocity Kalman filter over the reference boxes the runner gives it, no
// points at all (TrackerSpec::uses_points = false). Each of x, y, z and yaw is an independent
// position-velocity filter with white-acceleration process noise. At frame t the filter takes
// the reference box (frame t-1) as its measurement, then predicts to frame t's timestamp.
//
// In the protocol mode the reference is the tracker's own previous result, i.e. its own
// prediction: the innovation is zero, the velocity never changes, and the box moves with the
// velocity prior only (0 by default: the box stays where the first frame put it). That is the
// floor every point tracker must beat. With previous-GT reference boxes (the runner's diagnostic
// mode) it measures the true previous boxes and extrapolates them at the estimated velocity.
#include <array>

#include "src/core/params.hpp"
#include "src/trackers/tracker.hpp"

namespace sot::trackers {

struct KalmanParams {
  double prior_speed_mps = 0.0;      ///< [m/s] initial speed along the first box's heading
  double prior_speed_sigma_mps = 1.0;  ///< [m/s] standard deviation of the initial velocity
  double accel_sigma_mps2 = 2.0;     ///< [m/s^2] process noise: white acceleration (x, y)
  double vertical_accel_sigma_mps2 = 0.5;  ///< [m/s^2] process noise of z
  double yaw_accel_sigma_radps2 = 0.5;     ///< [rad/s^2] process noise of yaw
  double position_sigma_m = 0.1;     ///< [m] measurement noise of a reference box's centre
  double yaw_sigma_rad = 0.05;       ///< [rad] measurement noise of a reference box's yaw
  double default_dt_s = 0.5;         ///< [s] frame interval used when timestamps do not increase
};

const params::Schema<KalmanParams>& kalman_params_schema();

class KalmanTracker : public Tracker {
 public:
  explicit KalmanTracker(const KalmanParams& params) : params_(params) {}
  void init(const contracts::Frame& frame, const contracts::FirstBox& first) override;
  TrackOutput track(const contracts::Frame& frame, const Box& reference) override;

 private:
  /// One axis: state (position, velocity) and its 2x2 covariance (p00, p01, p11).
  struct Axis {
    double p = 0, v = 0;
    double c00 = 0, c01 = 0, c11 = 0;
    void predict(double dt, double accel_sigma);
    void update(double innovation, double sigma);
  };
  KalmanParams params_;
  std::array<Axis, 4> axes_{};  ///< x, y, z, yaw
  std::int64_t last_timestamp_ = 0;
  Box first_;
};

}  // namespace sot::trackers

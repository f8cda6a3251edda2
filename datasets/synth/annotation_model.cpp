#include "datasets/synth/annotation_model.hpp"

#include <algorithm>
#include <cmath>

namespace sot::synth {

BoxSlack draw_slack(const AnnotationParams& p, Rng& rng) {
  BoxSlack s;
  s.grow_wlh.x() = 2.0 * rng.uniform(p.slack_min_m, p.slack_max_m);
  s.grow_wlh.y() = 2.0 * rng.uniform(p.slack_min_m, p.slack_max_m);
  s.lift = rng.uniform(std::min(0.01, p.bottom_lift_max_m), p.bottom_lift_max_m);
  s.grow_wlh.z() = rng.uniform(0.0, p.slack_top_max_m) - s.lift;
  return s;
}

Box annotation_box(const Box& truth, const BoxSlack& slack, const AnnotationParams& p, Rng& jitter) {
  const Eigen::Vector3d wlh = truth.wlh + slack.grow_wlh;
  Eigen::Vector3d centre = truth.center;
  centre.z() += slack.lift + 0.5 * slack.grow_wlh.z();  // bottom face `lift` above the object's bottom
  centre.x() += jitter.normal(0.0, p.center_sd_m);
  centre.y() += jitter.normal(0.0, p.center_sd_m);
  centre.z() += jitter.normal(0.0, p.center_z_sd_m);
  const double yaw = truth.yaw() + jitter.normal(0.0, p.yaw_sd_deg * M_PI / 180.0);
  return Box::from_yaw(centre, wlh, wrap_angle(yaw));
}

}  // namespace sot::synth

#include "src/trackers/m2track_style/params.hpp"
#include "src/trackers/start_gate.hpp"

#include <numbers>

namespace sot::trackers {

m2track::RegistrationSettings M2TrackParams::registration() const {
  m2track::RegistrationSettings s;
  s.iterations = iterations;
  s.max_distance = max_distance_m;
  s.min_distance = min_distance_m;
  s.kernel_scale = kernel_scale_m;
  s.estimate_yaw = estimate_yaw;
  s.max_yaw_step = max_yaw_step_deg * std::numbers::pi / 180.0;
  s.estimate_z = estimate_z;
  s.prior_stiffness_xy = prior_stiffness_xy;
  s.prior_stiffness_z = prior_stiffness_z;
  s.prior_stiffness_yaw = prior_stiffness_yaw;
  return s;
}

m2track::CoarseSearch M2TrackParams::coarse_search() const {
  return {coarse_range_x_m, coarse_range_y_m, coarse_step_m, coarse_points};
}

const params::Schema<M2TrackParams>& m2track_params_schema() {
  using params::Range;
  using P = M2TrackParams;
  static const params::Schema<P> schema = [] {
    params::Schema<P> s;
    s.field("region_scale", &P::region_scale, "", "search region: the reference box's size times this", Range::between(1, 10))
        .field("region_offset_m", &P::region_offset_m, "m", "search region: plus this on every side", Range::between(0, 50))
        .field("segment_scale", &P::segment_scale, "", "target points: inside the box's size times this",
               Range::between(0.5, 5))
        .field("segment_offset_m", &P::segment_offset_m, "m", "target points: plus this on every side", Range::between(0, 5))
        .field("ground_margin_m", &P::ground_margin_m, "m", "points below the box bottom plus this are ground",
               Range::between(-5, 5))
        .field("cues", &P::cues, "",
               "virtual cues (Frame::source): sparse = only when the raw target has fewer than min_points; always; never",
               params::Check::one_of({"sparse", "always", "never"}))
        .field("min_points", &P::min_points, "", "fewer target or candidate points: the motion prior", Range::between(3, 100000))
        .field("max_source_points", &P::max_source_points, "", "frame t-1 target points registered (evenly strided)",
               Range::between(3, 1000000))
        .field("coarse_range_x_m", &P::coarse_range_x_m, "m", "coarse search around the prior: along the box length",
               Range::between(0, 20))
        .field("coarse_range_y_m", &P::coarse_range_y_m, "m", "coarse search: across the box", Range::between(0, 20))
        .field("coarse_step_m", &P::coarse_step_m, "m", "coarse search step (0: no coarse search)", Range::between(0, 10))
        .field("coarse_points", &P::coarse_points, "", "source points scored per coarse candidate", Range::between(1, 100000))
        .field("template_frames", &P::template_frames, "",
               "frame t-1 target too sparse: register the last segment that was not, at most this many frames old (0: never)",
               Range::between(0, 1000000))
        .field("iterations", &P::iterations, "", "Gauss-Newton steps of the registration", Range::between(1, 200))
        .field("max_distance_m", &P::max_distance_m, "m", "correspondence radius of the first step", Range::between(0.01, 10))
        .field("min_distance_m", &P::min_distance_m, "m", "correspondence radius of the last step", Range::between(0.01, 10))
        .field("kernel_scale_m", &P::kernel_scale_m, "m", "Geman-McClure scale of the first step", Range::between(0.001, 10))
        .field("estimate_yaw", &P::estimate_yaw, "", "register the yaw too (false: the reference box's yaw is kept)")
        .field("max_yaw_step_deg", &P::max_yaw_step_deg, "deg", "largest yaw change per step", Range::between(0, 90))
        .field("estimate_z", &P::estimate_z, "", "register dz too (false: the prior's dz)")
        .field("prior_stiffness_xy", &P::prior_stiffness_xy, "1/m^2",
               "registration penalty on leaving the motion prior in x and y (in kernel-weight units)", Range::between(0, 1e6))
        .field("prior_stiffness_z", &P::prior_stiffness_z, "1/m^2", "the same in z", Range::between(0, 1e6))
        .field("prior_stiffness_yaw", &P::prior_stiffness_yaw, "1/rad^2", "the same in yaw", Range::between(0, 1e6))
        .field("min_inlier_ratio", &P::min_inlier_ratio, "", "fewer target points matched at the end: the motion prior",
               Range::between(0, 1))
        .field("static_motion_m", &P::static_motion_m, "m", "a fitted motion shorter than this (and a small turn) is static",
               Range::between(0, 10))
        .field("static_yaw_deg", &P::static_yaw_deg, "deg", "the small turn of static_motion_m", Range::between(0, 180))
        .field("static_cost_margin", &P::static_cost_margin, "",
               "static also when no motion fits within this of the fitted motion (mean kernel cost 0..1)", Range::between(0, 1))
        .field("min_moving_inliers", &P::min_moving_inliers, "", "a moving decision needs this many matched target points",
               Range::between(0, 1000000))
        .field("refine", &P::refine, "", "shift the moved box so that it covers the segmented current points")
        .field("refine_quantile", &P::refine_quantile, "", "point extents along each box axis: the q and 1-q quantiles",
               Range::between(0, 0.49))
        .field("refine_max_shift_m", &P::refine_max_shift_m, "m", "largest refinement shift", Range::between(0, 10));
    start_gate_fields(s, &P::settle_frames, &P::start_max_m)
        .field("prior_damping", &P::prior_damping, "", "motion prior: the past boxes' constant velocity times this",
               Range::between(0, 1))
        .rule([](const P& p, const params::Value& v) {
          if (p.min_distance_m > p.max_distance_m) v.fail_at("min_distance_m", "must not exceed max_distance_m");
          if (p.coarse_step_m > 0 && (p.coarse_range_x_m / p.coarse_step_m + 1) * (p.coarse_range_y_m / p.coarse_step_m + 1) > 10000)
            v.fail_at("coarse_step_m", "gives more than 10000 coarse candidates");
        });
    return s;
  }();
  return schema;
}

}  // namespace sot::trackers

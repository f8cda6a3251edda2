#pragma once
// The parameters of `m2track-style`, read with the one parameter reader (src/core/params.hpp).
#include <string>

#include "src/core/params.hpp"
#include "src/trackers/m2track_style/registration.hpp"

namespace sot::trackers {

struct M2TrackParams {
  // Search region (PROTOCOL section 4, M2Track): the reference box, size x region_scale, plus
  // region_offset_m on every side, in the reference box's frame; both frames are cropped to it.
  double region_scale = 1.25;        ///< []
  double region_offset_m = 2.0;      ///< [m]
  // Segmentation of the target in frame t-1 and of its points in frame t.
  double segment_scale = 1.1;        ///< target = points inside the box x segment_scale ...
  double segment_offset_m = 0.1;     ///< ... plus this on every side [m]
  double ground_margin_m = 0.3;      ///< points below the box bottom + this are ground [m]
  std::string cues = "sparse";       ///< virtual cues: "sparse" (only where the raw target is too sparse), "always", "never"
  int min_points = 8;                ///< fewer target or candidate points: the motion prior
  int max_source_points = 256;       ///< target points of frame t-1 used (evenly strided)
  int template_frames = 5;           ///< frame t-1 too sparse: register the last segment that was not, if this recent
  // Registration (registration.hpp): a coarse search around the prior, then robust ICP.
  double coarse_range_x_m = 2.5;     ///< along the box length [m]
  double coarse_range_y_m = 0.5;     ///< across [m]
  double coarse_step_m = 0.5;        ///< [m] (0: no coarse search)
  int coarse_points = 32;            ///< source points scored per candidate
  int iterations = 12;
  double max_distance_m = 1.0;       ///< correspondence radius of the first step [m]
  double min_distance_m = 0.25;      ///< ... of the last step [m]
  double kernel_scale_m = 1.0;       ///< Geman-McClure scale of the first step [m]
  bool estimate_yaw = true;          ///< false: the yaw of the reference box is kept (as P2P)
  double max_yaw_step_deg = 10.0;    ///< largest yaw change per Gauss-Newton step [deg]
  bool estimate_z = false;           ///< false: dz is the prior's (ground vehicles stay on the ground)
  double prior_stiffness_xy = 2.0;   ///< registration penalty on leaving the prior [1/m^2, kernel-weight units]
  double prior_stiffness_z = 2.0;    ///< [1/m^2]
  double prior_stiffness_yaw = 8.0;  ///< [1/rad^2]
  double min_inlier_ratio = 0.3;     ///< fewer target points matched at the end: the motion prior
  // Static / moving state.
  double static_motion_m = 0.1;      ///< a fitted motion shorter than this (and |dyaw| < static_yaw_deg) is static [m]
  double static_yaw_deg = 1.0;       ///< [deg]
  double static_cost_margin = 0.15;  ///< static also when no motion fits within this of the fitted one (mean cost, 0..1)
  int min_moving_inliers = 15;       ///< a moving decision needs this many matched target points
  // Refinement of the moved box from the segmented frame-t points.
  bool refine = true;
  double refine_quantile = 0.05;     ///< point extents are the q and 1-q quantiles along each box axis
  double refine_max_shift_m = 0.5;   ///< [m]
  // Motion prior: the constant velocity of the past reference boxes, damped.
  double prior_damping = 0.7;        ///< [] 0: no motion, 1: full constant velocity
  // The start gate (src/trackers/start_gate.hpp).
  int settle_frames = 3;             ///< frames held still before the gate applies (0: off)
  double start_max_m = 1.0;          ///< [m] the longest first step of a settled box

  m2track::RegistrationSettings registration() const;
  m2track::CoarseSearch coarse_search() const;
};

const params::Schema<M2TrackParams>& m2track_params_schema();

}  // namespace sot::trackers

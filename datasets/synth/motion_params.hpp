#pragma once
// Parameters of the agents' motion and of the annotation model, filled from the preset blocks
// `motion` and `annotation` (datasets/synth/README.md). Kept apart from WorldParams so each block
// is one plain struct with defaults and units.
namespace sot::synth {

/// How agents move. Moving shares: the share of a category's agents in a scene's world that move
/// at some time of the scene (the rest are parked / standing); the generator converts parked or
/// standing agents into movers (cars and trucks pull out of parking lanes, parked bicycles and
/// motorcycles are ridden off, standing pedestrians start walking) and walking pedestrians or
/// riding cyclists into standing / parked ones until the share is met, as far as such agents
/// exist. The only real evidence at hand: the two real nuScenes samples of PROTOCOL.md section 1
/// (4 of 8 and 2 of 20 cars moving, 22 of 28 and about 6 of 7 pedestrians).
struct MotionParams {
  double car_moving_share = 0.6;          ///< cars (incl. police / emergency cars)
  double truck_moving_share = 0.45;
  double motorcycle_moving_share = 0.5;
  double bicycle_moving_share = 0.5;
  double pedestrian_moving_share = 0.8;   ///< adults, children, police officers (not construction workers)
  // Physical limits [SI units] (tested on every moving agent, tests/synth/motion_test.cpp)
  double vehicle_max_speed_mps = 16.0;          ///< cars, trucks, buses, trailers, motorcycles [m/s]
  double vehicle_max_accel_mps2 = 3.0;          ///< |longitudinal acceleration| [m/s^2]
  double vehicle_min_turn_radius_m = 4.5;       ///< curvature <= 1 / this [m]
  double cycle_max_speed_mps = 8.0;             ///< bicycles [m/s]
  double pedestrian_max_speed_mps = 2.2;        ///< [m/s]
  double pedestrian_max_accel_mps2 = 1.5;       ///< [m/s^2]
  double pedestrian_max_turn_rate_dps = 120.0;  ///< [deg/s]
  // Vehicles: speed changes and lateral motion within the lane
  double speed_change_sd_mps = 1.5;       ///< speed change between knots of a cruise profile, 3-7 s apart [m/s]
  double lane_wander_sd_m = 0.15;         ///< lateral wander of vehicles inside their lane [m] (motorcycles x2.5)
  double lane_change_prob = 0.3;          ///< chance that a vehicle on a road with 2+ lanes per direction changes lane once
  // Pedestrians: a correlated random walk of heading and speed
  double pedestrian_heading_sd_dps = 25.0;  ///< heading noise [deg / sqrt(s)]
  double pedestrian_speed_sd_mps = 0.15;    ///< speed wander around the preferred speed [m/s]
  double pedestrian_pause_rate_hz = 0.04;   ///< rate of pauses (1-6 s) [1/s]
  double pedestrian_turn_back_rate_hz = 0.02;  ///< rate of turning back [1/s]
  double pedestrian_group_prob = 0.3;       ///< chance that a walker has 1-2 companions walking beside it

  bool operator==(const MotionParams&) const = default;
};

/// The annotation model: what a human label adds to the true pose of an object.
struct AnnotationParams {
  double center_sd_m = 0.04;     ///< per-keyframe jitter of the box centre, each horizontal axis [m]
  double center_z_sd_m = 0.02;   ///< per-keyframe jitter of the box centre height [m]
  double yaw_sd_deg = 1.0;       ///< per-keyframe jitter of the heading [deg]
  double slack_min_m = 0.02;     ///< per instance: each face lies this much (uniform min..max) outside the object [m]
  double slack_max_m = 0.08;
  double slack_top_max_m = 0.06; ///< top face above the object's top, uniform 0..this [m]
  double bottom_lift_max_m = 0.04;  ///< bottom face above the ground, uniform 0.01..this [m] (keeps ground returns out, as real boxes do)

  bool operator==(const AnnotationParams&) const = default;
};

}  // namespace sot::synth

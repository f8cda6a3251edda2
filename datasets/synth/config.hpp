#pragma once
// Parameters of the dataset generator, one plain struct per component with defaults and units
// (filled from a preset file, configs/presets/<name>.json, by the schemas of config.cpp with the
// one parameter reader, src/core/params.hpp: unknown keys, wrong types and values out of bounds
// are rejected by name).
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "datasets/synth/segmentor_params.hpp"
#include "src/core/params.hpp"
#include "datasets/synth/motion_params.hpp"

namespace sot::synth {

/// The world of one scene: road layout, static occluders and agent densities.
struct WorldParams {
  // Road layout
  double lane_width_m = 3.4;                 ///< width of one lane [m]
  int max_lanes_per_direction = 2;           ///< lanes per direction are drawn from 1..this
  double sidewalk_width_min_m = 2.5;         ///< sidewalk width range [m]
  double sidewalk_width_max_m = 4.5;
  double parking_lane_prob = 0.45;            ///< share of road sides with a parking lane
  double parking_lane_width_m = 2.3;         ///< [m]
  double cross_street_spacing_m = 110.0;     ///< mean distance between cross streets along straight route pieces [m]
  double cross_street_half_length_m = 220.0; ///< cross streets extend this far either side of the route [m]
  double turn_prob = 0.35;                   ///< chance that a route piece is a 90 deg turn at an intersection
  double curve_prob = 0.25;                  ///< chance that a route piece is a gentle curve
  // Static occluders
  double building_prob = 0.5;                ///< chance that a frontage lot holds a building
  double parking_lot_prob = 0.10;            ///< chance that a frontage lot is a parking lot of parked cars
  double building_height_min_m = 5.0;        ///< building height range [m]
  double building_height_max_m = 40.0;
  double wall_prob = 0.25;                   ///< chance of a wall along an empty / vegetated lot
  double tree_spacing_m = 11.0;              ///< spacing of street trees where a side has them [m]
  double tree_side_prob = 0.35;              ///< share of road sides with street trees
  double pole_spacing_m = 30.0;              ///< spacing of street lights / poles [m]
  // Agents
  double moving_vehicles_per_100m_lane = 0.3949;    ///< density of moving vehicles per lane [1/100 m]
  double parked_occupancy = 0.2284;                ///< share of parking slots taken
  std::vector<double> parked_mix = {0.8599, 0.1010, 0.0261, 0.0130};  ///< weights of parking-lane vehicles: car, truck, trailer, motorcycle
  std::vector<double> parking_lot_mix = {0.8490, 0.1247, 0.0262};    ///< weights of parking-lot vehicles: car, truck, trailer
  double parking_lot_occupancy_min = 0.1407;       ///< range of a parking lot's occupancy
  double parking_lot_occupancy_max = 0.2965;
  double pedestrians_per_100m_sidewalk = 0.97;    ///< pedestrians per sidewalk [1/100 m]
  double pedestrian_walking_share = 0.6;         ///< share of sidewalk pedestrians walking (rest stand)
  int crossing_pedestrians_max = 4;              ///< crossing pedestrians per crosswalk drawn from 0..this
  double cyclists_per_100m = 0.1;               ///< riding cyclists per road [1/100 m]
  double parked_bicycles_per_100m = 0.1;         ///< parked bicycles per sidewalk [1/100 m]
  double roadwork_prob = 0.65;                    ///< chance of a roadwork zone (barriers, cones, workers) per road
  double size_sd = 0.08;                         ///< relative standard deviation of instance sizes around the taxonomy means
  std::vector<double> vehicle_mix = {0.6539, 0.1425, 0.0941, 0.0314, 0.0630, 0.0151};  ///< weights of moving vehicles: car, truck, bus, motorcycle, truck with trailer, emergency/police car
  // Ego
  double ego_speed_max_mps = 11.0;           ///< cruise speed range top [m/s]
  double ego_stationary_prob = 0.12;         ///< chance that the ego stands still for the whole scene
  double ego_stop_prob = 0.3;                ///< chance of one stop (red light) during the scene
  double lateral_accel_mps2 = 2.5;           ///< speed limit in curves: v <= sqrt(a * radius) [m/s^2]
  // Annotation
  double annotation_range_m = 95.0;          ///< agents with box centre within this horizontal distance of the ego are annotated [m]

  bool operator==(const WorldParams&) const = default;
};

/// The LIDAR_TOP model (HDL-32E of the real rig).
struct LidarParams {
  int rings = 32;
  double elevation_min_deg = -30.67;         ///< elevation of ring 0 [deg]
  double elevation_max_deg = 10.67;          ///< elevation of ring 31 [deg]
  int azimuth_steps = 1084;                  ///< firings per ring per scan
  double start_azimuth_deg = -172.09;        ///< azimuth of the first firing in the sensor frame; the head turns clockwise [deg]
  double sweep_duration_s = 0.05;            ///< one revolution (20 Hz) [s]
  bool simulate_rotation = true;             ///< ego moves during the sweep; points are compensated to the scan timestamp
  double max_range_m = 100.0;                ///< no return beyond [m]
  double range_noise_m = 0.02;               ///< standard deviation of the range noise [m]
  double dropout_prob = 0.015;               ///< random loss of a return
  double detection_range_m = 85.0;           ///< range at which a surface of reflectivity 0.1 at normal incidence returns with probability 1 - 1/e [m]
  double intensity_scale = 225.0;            ///< intensity = scale * reflectivity * (0.35 + 0.65 |cos incidence|) * noise, clamped to 0..255
  double intensity_noise_sd = 0.3;           ///< log-normal noise of the intensity

  bool operator==(const LidarParams&) const = default;
};

/// What a preset writes.
struct OutputParams {
  int scenes = 10;                 ///< number of scenes
  int keyframes_per_scene = 40;    ///< 2 Hz samples per scene (a 20 s scene has 40)
  std::string scene_names = "val"; ///< split whose official scene names are used ("val", "trainval" = train + val, or "train_track")
  bool tables_only = false;        ///< write the tables only, at the real sensor rates (lidar 20 Hz, cameras 12 Hz, radars 13 Hz)
  bool images = true;              ///< write camera JPEGs (masks are written in any case unless tables_only)
  int jpeg_quality = 90;           ///< 0..100
  bool masks = true;               ///< write instance-mask files
  /// Image sizes "WxH" the simulated segmentor runs at on every camera image (masks on): the
  /// cameras' own size writes masks/, each smaller size a mask set masks@WxH/ from a masks-only
  /// render at that size (same segmentor parameters, in that run's pixels; same seed).
  std::vector<std::string> segmentor_sizes = {"1600x900", "800x450"};
  bool match_trainval_counts = false;  ///< tables_only, 850 scenes: keyframes and sweeps at the real v1.0-trainval sample / sample_data counts
  long target_instances = 0;       ///< tables_only: keep exactly this many instances (0 = every candidate)
  long target_annotations = 0;     ///< tables_only: keep exactly this many sample_annotations (0 = every one of the kept instances)

  bool operator==(const OutputParams&) const = default;
};

struct GeneratorConfig {
  std::string preset = "custom";  ///< preset name, required in a file (goes into the version folder: v1.0-synth-<preset>)
  OutputParams output;
  WorldParams world;
  LidarParams lidar;
  SegmentorParams segmentor;
  MotionParams motion;          ///< the `motion` block (motion_params.hpp)
  AnnotationParams annotation;  ///< the `annotation` block (motion_params.hpp)

  std::string version() const { return "v1.0-synth-" + preset; }
  bool operator==(const GeneratorConfig&) const = default;
};

/// The declaration of every preset key (defaults, units, bounds, descriptions).
const params::Schema<GeneratorConfig>& generator_schema();
/// Parses a preset; `file` names the source in errors (InputError naming the key path).
GeneratorConfig config_from_json(const nlohmann::json& j, const std::string& file);
nlohmann::json to_json(const GeneratorConfig& c);
/// Loads a preset by name from the presets embedded at build time (configs/presets/*.json).
GeneratorConfig builtin_preset(const std::string& name);
std::vector<std::string> builtin_preset_names();
/// Loads a preset file.
GeneratorConfig load_preset_file(const std::string& path);

}  // namespace sot::synth

#include "datasets/synth/config.hpp"

#include <algorithm>

#include "datasets/synth/presets_embedded.hpp"
#include "datasets/synth/rig.hpp"
#include "src/core/error.hpp"
#include "src/masks/mask_source.hpp"

namespace sot::synth {
namespace {

using params::Check;
using params::Range;

const Range kProbability = Range::between(0, 1);
const Range kPositive = Range::above(0);
const Range kNonNegative = Range::at_least(0);

const params::Schema<WorldParams>& world_schema() {
  using P = WorldParams;
  static const params::Schema<P> schema =
      params::Schema<P>()
          // Road layout
          .field("lane_width_m", &P::lane_width_m, "m", "width of one lane", kPositive)
          .field("max_lanes_per_direction", &P::max_lanes_per_direction, "", "lanes per direction are drawn from 1..this", Range::between(1, 8))
          .field("sidewalk_width_min_m", &P::sidewalk_width_min_m, "m", "sidewalk width range, lower end", kPositive)
          .field("sidewalk_width_max_m", &P::sidewalk_width_max_m, "m", "sidewalk width range, upper end", kPositive)
          .field("parking_lane_prob", &P::parking_lane_prob, "", "share of road sides with a parking lane", kProbability)
          .field("parking_lane_width_m", &P::parking_lane_width_m, "m", "width of a parking lane", kPositive)
          .field("cross_street_spacing_m", &P::cross_street_spacing_m, "m", "mean distance between cross streets along straight route pieces", kPositive)
          .field("cross_street_half_length_m", &P::cross_street_half_length_m, "m", "cross streets extend this far either side of the route", kPositive)
          .field("turn_prob", &P::turn_prob, "", "chance that a route piece is a 90 deg turn at an intersection", kProbability)
          .field("curve_prob", &P::curve_prob, "", "chance that a route piece is a gentle curve", kProbability)
          // Static occluders
          .field("building_prob", &P::building_prob, "", "chance that a frontage lot holds a building", kProbability)
          .field("parking_lot_prob", &P::parking_lot_prob, "", "chance that a frontage lot is a parking lot of parked cars", kProbability)
          .field("building_height_min_m", &P::building_height_min_m, "m", "building height range, lower end", kPositive)
          .field("building_height_max_m", &P::building_height_max_m, "m", "building height range, upper end", kPositive)
          .field("wall_prob", &P::wall_prob, "", "chance of a wall along an empty / vegetated lot", kProbability)
          .field("tree_spacing_m", &P::tree_spacing_m, "m", "spacing of street trees where a side has them", kPositive)
          .field("tree_side_prob", &P::tree_side_prob, "", "share of road sides with street trees", kProbability)
          .field("pole_spacing_m", &P::pole_spacing_m, "m", "spacing of street lights / poles", kPositive)
          // Agents
          .field("moving_vehicles_per_100m_lane", &P::moving_vehicles_per_100m_lane, "1/100 m", "density of moving vehicles per lane", kNonNegative)
          .field("parked_occupancy", &P::parked_occupancy, "", "share of parking slots taken", kProbability)
          .field("parked_mix", &P::parked_mix, "", "weights of parking-lane vehicles: car, truck, trailer, motorcycle", Check::count(4, kNonNegative))
          .field("parking_lot_mix", &P::parking_lot_mix, "", "weights of parking-lot vehicles: car, truck, trailer", Check::count(3, kNonNegative))
          .field("parking_lot_occupancy_min", &P::parking_lot_occupancy_min, "", "range of a parking lot's occupancy, lower end", kProbability)
          .field("parking_lot_occupancy_max", &P::parking_lot_occupancy_max, "", "range of a parking lot's occupancy, upper end", kProbability)
          .field("pedestrians_per_100m_sidewalk", &P::pedestrians_per_100m_sidewalk, "1/100 m", "pedestrians per sidewalk", kNonNegative)
          .field("pedestrian_walking_share", &P::pedestrian_walking_share, "", "share of sidewalk pedestrians walking (the rest stand)", kProbability)
          .field("crossing_pedestrians_max", &P::crossing_pedestrians_max, "", "crossing pedestrians per crosswalk are drawn from 0..this", Range::between(0, 100))
          .field("cyclists_per_100m", &P::cyclists_per_100m, "1/100 m", "riding cyclists per road", kNonNegative)
          .field("parked_bicycles_per_100m", &P::parked_bicycles_per_100m, "1/100 m", "parked bicycles per sidewalk", kNonNegative)
          .field("roadwork_prob", &P::roadwork_prob, "", "chance of a roadwork zone (barriers, cones, workers) per road", kProbability)
          .field("size_sd", &P::size_sd, "", "relative standard deviation of instance sizes around the taxonomy means", Range::between(0, 0.5))
          .field("vehicle_mix", &P::vehicle_mix, "",
                 "weights of moving vehicles: car, truck, bus, motorcycle, truck with trailer, emergency/police car", Check::count(6, kNonNegative))
          // Ego
          .field("ego_speed_max_mps", &P::ego_speed_max_mps, "m/s", "top of the ego's cruise speed range", kNonNegative)
          .field("ego_stationary_prob", &P::ego_stationary_prob, "", "chance that the ego stands still for the whole scene", kProbability)
          .field("ego_stop_prob", &P::ego_stop_prob, "", "chance of one stop (red light) during the scene", kProbability)
          .field("lateral_accel_mps2", &P::lateral_accel_mps2, "m/s^2", "speed limit in curves: v <= sqrt(a * radius)", kPositive)
          // Annotation
          .field("annotation_range_m", &P::annotation_range_m, "m", "agents with box centre within this horizontal distance of the ego are annotated", kPositive)
          .rule([](const P& p, const params::Value& v) {
            if (p.sidewalk_width_min_m > p.sidewalk_width_max_m) v.fail_at("sidewalk_width_min_m", "is larger than sidewalk_width_max_m");
            if (p.building_height_min_m > p.building_height_max_m) v.fail_at("building_height_min_m", "is larger than building_height_max_m");
            if (p.parking_lot_occupancy_min > p.parking_lot_occupancy_max)
              v.fail_at("parking_lot_occupancy_min", "is larger than parking_lot_occupancy_max");
          });
  return schema;
}

const params::Schema<LidarParams>& lidar_schema() {
  using P = LidarParams;
  static const params::Schema<P> schema =
      params::Schema<P>()
          .field("rings", &P::rings, "", "laser rings (HDL-32E: 32)", Range::between(2, 255))
          .field("elevation_min_deg", &P::elevation_min_deg, "deg", "elevation of ring 0", Range::between(-90, 90))
          .field("elevation_max_deg", &P::elevation_max_deg, "deg", "elevation of the highest ring", Range::between(-90, 90))
          .field("azimuth_steps", &P::azimuth_steps, "", "firings per ring per scan", Range::between(8, 1 << 16))
          .field("start_azimuth_deg", &P::start_azimuth_deg, "deg", "azimuth of the first firing in the sensor frame; the head turns clockwise", Range::between(-360, 360))
          .field("sweep_duration_s", &P::sweep_duration_s, "s", "one revolution (20 Hz: 0.05)", Range::between(1e-3, 1))
          .field("simulate_rotation", &P::simulate_rotation, "", "the ego moves during the sweep; points are compensated to the scan timestamp")
          .field("max_range_m", &P::max_range_m, "m", "no return beyond", Range::above(1))
          .field("range_noise_m", &P::range_noise_m, "m", "standard deviation of the range noise", kNonNegative)
          .field("dropout_prob", &P::dropout_prob, "", "random loss of a return", kProbability)
          .field("detection_range_m", &P::detection_range_m, "m",
                 "range at which a surface of reflectivity 0.1 at normal incidence returns with probability 1 - 1/e", kPositive)
          .field("intensity_scale", &P::intensity_scale, "",
                 "intensity = scale * reflectivity * (0.35 + 0.65 |cos incidence|) * noise, clamped to 0..255", kNonNegative)
          .field("intensity_noise_sd", &P::intensity_noise_sd, "", "log-normal noise of the intensity", kNonNegative)
          .rule([](const P& p, const params::Value& v) {
            if (!(p.elevation_min_deg < p.elevation_max_deg)) v.fail_at("elevation_min_deg", "must be below elevation_max_deg");
          });
  return schema;
}

// output.segmentor_sizes: each WxH within the cameras' images, none twice, the cameras' own size
// among them (its masks are masks/, which the mask files source reads). Every camera of the rig
// has one size. Called with the block only when the key is given (the default passes).
void check_segmentor_sizes(const std::vector<std::string>& sizes, const params::Value& v) {
  if (!v.has("segmentor_sizes")) return;
  const params::Value list = v.at("segmentor_sizes");
  const RigCamera& camera = nuscenes_rig().cameras.front();
  const std::string own = std::to_string(camera.width) + "x" + std::to_string(camera.height);
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    int width = 0, height = 0;
    try {
      masks::parse_resolution(sizes[i], width, height, list.path_of(i));
    } catch (const InputError& e) {
      list.at(i).fail(e.problem());
    }
    if (width > camera.width || height > camera.height)
      list.at(i).fail(sizes[i] + " is larger than the camera images, " + own + " (the segmentor runs on them or on smaller ones)");
    if (std::find(sizes.begin(), sizes.begin() + static_cast<std::ptrdiff_t>(i), sizes[i]) != sizes.begin() + static_cast<std::ptrdiff_t>(i))
      list.at(i).fail("\"" + sizes[i] + "\" is given twice");
  }
  if (std::find(sizes.begin(), sizes.end(), own) == sizes.end())
    list.fail("must include the cameras' own size " + own + " (its masks are masks/, the dataset's mask files)");
}

const params::Schema<OutputParams>& output_schema() {
  using P = OutputParams;
  static const params::Schema<P> schema =
      params::Schema<P>()
          .field("scenes", &P::scenes, "", "number of scenes", Range::between(1, 100000))
          .field("keyframes_per_scene", &P::keyframes_per_scene, "", "2 Hz samples per scene (a 20 s scene has 40)", Range::between(1, 100000))
          .field("scene_names", &P::scene_names, "", "split whose official scene names are used (trainval = train + val; train_track = the tracking half of train, for `sotbench train`)", Check::one_of({"val", "trainval", "train_track"}))
          .field("tables_only", &P::tables_only, "", "write the tables only, at the real sensor rates (lidar 20 Hz, cameras 12 Hz, radars 13 Hz)")
          .field("images", &P::images, "", "write camera JPEGs (masks are written in any case unless tables_only)")
          .field("jpeg_quality", &P::jpeg_quality, "", "JPEG quality", Range::between(0, 100))
          .field("masks", &P::masks, "", "write instance-mask files")
          .field("segmentor_sizes", &P::segmentor_sizes, "",
                 "image sizes WxH the simulated segmentor runs at on every camera image (each at most the cameras' 1600x900, none "
                 "twice): the cameras' own size, required, writes masks/, each smaller one the mask set masks@WxH/ (a masks-only "
                 "render at that size; the same segmentor parameters, in its pixels; the same seed)",
                 Check::non_empty())
          .field("match_trainval_counts", &P::match_trainval_counts, "",
                 "tables_only, 850 scenes: keyframes and sweeps at the real v1.0-trainval sample / sample_data counts")
          .field("target_instances", &P::target_instances, "", "tables_only: keep exactly this many instances (0 = every candidate)", kNonNegative)
          .field("target_annotations", &P::target_annotations, "",
                 "tables_only: keep exactly this many sample_annotations (0 = every one of the kept instances)", kNonNegative)
          .rule([](const P& p, const params::Value& v) {
            if (!p.tables_only && (p.target_instances != 0 || p.target_annotations != 0))
              v.fail_at(p.target_instances ? "target_instances" : "target_annotations",
                        "needs output.tables_only (data files would show dropped instances)");
            if (p.target_annotations != 0 && p.target_annotations < p.target_instances)
              v.fail_at("target_annotations", "must be >= output.target_instances (every instance has an annotation)");
            check_segmentor_sizes(p.segmentor_sizes, v);
          });
  return schema;
}

// The motion and annotation blocks (datasets/synth/motion_params.hpp).
const params::Schema<MotionParams>& motion_schema() {
  using P = MotionParams;
  static const params::Schema<P> schema =
      params::Schema<P>()
          // Moving shares
          .field("car_moving_share", &P::car_moving_share, "", "share of a scene's cars (incl. police / emergency) that move at some time", kProbability)
          .field("truck_moving_share", &P::truck_moving_share, "", "share of a scene's trucks that move", kProbability)
          .field("motorcycle_moving_share", &P::motorcycle_moving_share, "", "share of a scene's motorcycles that move", kProbability)
          .field("bicycle_moving_share", &P::bicycle_moving_share, "", "share of a scene's bicycles that are ridden", kProbability)
          .field("pedestrian_moving_share", &P::pedestrian_moving_share, "", "share of a scene's pedestrians (not construction workers) that walk", kProbability)
          // Physical limits
          .field("vehicle_max_speed_mps", &P::vehicle_max_speed_mps, "m/s", "top speed of cars, trucks, buses, trailers, motorcycles", kPositive)
          .field("vehicle_max_accel_mps2", &P::vehicle_max_accel_mps2, "m/s^2", "largest |longitudinal acceleration| of vehicles", kPositive)
          .field("vehicle_min_turn_radius_m", &P::vehicle_min_turn_radius_m, "m", "vehicle path curvature <= 1 / this", kPositive)
          .field("cycle_max_speed_mps", &P::cycle_max_speed_mps, "m/s", "top speed of bicycles", kPositive)
          .field("pedestrian_max_speed_mps", &P::pedestrian_max_speed_mps, "m/s", "top walking speed", kPositive)
          .field("pedestrian_max_accel_mps2", &P::pedestrian_max_accel_mps2, "m/s^2", "largest |acceleration| of walkers", kPositive)
          .field("pedestrian_max_turn_rate_dps", &P::pedestrian_max_turn_rate_dps, "deg/s", "largest turn rate of walkers", kPositive)
          // Vehicles
          .field("speed_change_sd_mps", &P::speed_change_sd_mps, "m/s", "speed change between knots of a cruise profile, 3-7 s apart", kNonNegative)
          .field("lane_wander_sd_m", &P::lane_wander_sd_m, "m", "lateral wander of vehicles inside their lane (motorcycles x2.5)", kNonNegative)
          .field("lane_change_prob", &P::lane_change_prob, "", "chance that a vehicle on a road with 2+ lanes per direction changes lane once", kProbability)
          // Pedestrians: a correlated random walk of heading and speed
          .field("pedestrian_heading_sd_dps", &P::pedestrian_heading_sd_dps, "deg/sqrt(s)", "heading noise of walkers", kNonNegative)
          .field("pedestrian_speed_sd_mps", &P::pedestrian_speed_sd_mps, "m/s", "speed wander around the preferred speed", kNonNegative)
          .field("pedestrian_pause_rate_hz", &P::pedestrian_pause_rate_hz, "1/s", "rate of pauses (1-6 s)", kNonNegative)
          .field("pedestrian_turn_back_rate_hz", &P::pedestrian_turn_back_rate_hz, "1/s", "rate of turning back", kNonNegative)
          .field("pedestrian_group_prob", &P::pedestrian_group_prob, "", "chance that a walker has 1-2 companions walking beside it", kProbability);
  return schema;
}

const params::Schema<AnnotationParams>& annotation_schema() {
  using P = AnnotationParams;
  const Range kSmall = Range::between(0, 1);
  static const params::Schema<P> schema =
      params::Schema<P>()
          .field("center_sd_m", &P::center_sd_m, "m", "per-keyframe jitter of the box centre, each horizontal axis", kSmall)
          .field("center_z_sd_m", &P::center_z_sd_m, "m", "per-keyframe jitter of the box centre height", kSmall)
          .field("yaw_sd_deg", &P::yaw_sd_deg, "deg", "per-keyframe jitter of the heading", kSmall)
          .field("slack_min_m", &P::slack_min_m, "m", "per instance: each side face lies uniform(min, max) outside the object", kSmall)
          .field("slack_max_m", &P::slack_max_m, "m", "upper end of the side-face slack", kSmall)
          .field("slack_top_max_m", &P::slack_top_max_m, "m", "top face above the object's top, uniform 0..this", kSmall)
          .field("bottom_lift_max_m", &P::bottom_lift_max_m, "m", "bottom face above the ground, uniform 0.01..this (keeps ground returns out)", kSmall)
          .rule([](const P& p, const params::Value& v) {
            if (p.slack_max_m < p.slack_min_m) v.fail_at("slack_max_m", "must be >= slack_min_m");
          });
  return schema;
}

}  // namespace

const params::Schema<GeneratorConfig>& generator_schema() {
  static const params::Schema<GeneratorConfig> schema =
      params::Schema<GeneratorConfig>()
          .required("preset", &GeneratorConfig::preset, "", "preset name (the version folder is v1.0-synth-<preset>)", [] {
            Check c = Check::non_empty();
            c.max_size = 64;
            return c;
          }())
          .block("output", &GeneratorConfig::output, output_schema())
          .block("world", &GeneratorConfig::world, world_schema())
          .block("lidar", &GeneratorConfig::lidar, lidar_schema())
          .block("motion", &GeneratorConfig::motion, motion_schema())
          .block("annotation", &GeneratorConfig::annotation, annotation_schema())
          .block("segmentor", &GeneratorConfig::segmentor, segmentor_schema());
  return schema;
}

GeneratorConfig config_from_json(const nlohmann::json& j, const std::string& file) { return generator_schema().read(j, file); }

nlohmann::json to_json(const GeneratorConfig& c) { return generator_schema().to_json(c); }

std::vector<std::string> builtin_preset_names() {
  std::vector<std::string> names;
  for (const auto& p : kEmbeddedPresets) names.emplace_back(p.name);
  return names;
}

GeneratorConfig builtin_preset(const std::string& name) {
  for (const auto& p : kEmbeddedPresets) {
    if (p.name == name) {
      const std::string file = "configs/presets/" + name + ".json";
      return config_from_json(params::parse(p.json, file), file);
    }
  }
  std::string known;
  for (const auto& n : builtin_preset_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("", "--preset", "unknown preset '" + name + "' (known: " + known + ")");
}

GeneratorConfig load_preset_file(const std::string& path) { return config_from_json(params::load(path), path); }

}  // namespace sot::synth

#include "datasets/synth/config.hpp"

#include <set>

#include "datasets/synth/presets_embedded.hpp"
#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"

namespace sot::synth {
namespace {

// Reads the fields of one block, remembering which keys were used; finish() rejects the rest.
class BlockReader {
 public:
  BlockReader(const nlohmann::json& j, std::string file, std::string block)
      : j_(j), file_(std::move(file)), block_(std::move(block)) {
    if (!j_.is_object()) throw InputError(file_, block_, "expected a JSON object");
  }
  template <class T>
  void field(const char* key, T& value) {
    used_.insert(key);
    const auto it = j_.find(key);
    if (it == j_.end()) return;
    try {
      value = it->template get<T>();
    } catch (const nlohmann::json::exception& e) {
      throw InputError(file_, where(key), std::string("wrong type: ") + e.what());
    }
  }
  void finish() const {
    for (const auto& [key, v] : j_.items()) {
      if (key == "about" || key == "comment") continue;
      if (!used_.count(key)) throw InputError(file_, where(key), "unknown key '" + key + "'");
    }
  }
  std::string where(const std::string& key) const { return block_.empty() ? key : block_ + "." + key; }

 private:
  const nlohmann::json& j_;
  std::string file_, block_;
  std::set<std::string> used_;
};

// One list of fields per struct serves both reading and writing.
template <class F>
void visit(WorldParams& p, F&& f) {
  f("lane_width_m", p.lane_width_m);
  f("max_lanes_per_direction", p.max_lanes_per_direction);
  f("sidewalk_width_min_m", p.sidewalk_width_min_m);
  f("sidewalk_width_max_m", p.sidewalk_width_max_m);
  f("parking_lane_prob", p.parking_lane_prob);
  f("parking_lane_width_m", p.parking_lane_width_m);
  f("cross_street_spacing_m", p.cross_street_spacing_m);
  f("cross_street_half_length_m", p.cross_street_half_length_m);
  f("turn_prob", p.turn_prob);
  f("curve_prob", p.curve_prob);
  f("building_prob", p.building_prob);
  f("parking_lot_prob", p.parking_lot_prob);
  f("building_height_min_m", p.building_height_min_m);
  f("building_height_max_m", p.building_height_max_m);
  f("wall_prob", p.wall_prob);
  f("tree_spacing_m", p.tree_spacing_m);
  f("tree_side_prob", p.tree_side_prob);
  f("pole_spacing_m", p.pole_spacing_m);
  f("moving_vehicles_per_100m_lane", p.moving_vehicles_per_100m_lane);
  f("parked_occupancy", p.parked_occupancy);
  f("parking_lot_occupancy_min", p.parking_lot_occupancy_min);
  f("parking_lot_occupancy_max", p.parking_lot_occupancy_max);
  f("pedestrians_per_100m_sidewalk", p.pedestrians_per_100m_sidewalk);
  f("pedestrian_walking_share", p.pedestrian_walking_share);
  f("crossing_pedestrians_max", p.crossing_pedestrians_max);
  f("cyclists_per_100m", p.cyclists_per_100m);
  f("parked_bicycles_per_100m", p.parked_bicycles_per_100m);
  f("roadwork_prob", p.roadwork_prob);
  f("size_sd", p.size_sd);
  f("vehicle_mix", p.vehicle_mix);
  f("ego_speed_max_mps", p.ego_speed_max_mps);
  f("ego_stationary_prob", p.ego_stationary_prob);
  f("ego_stop_prob", p.ego_stop_prob);
  f("lateral_accel_mps2", p.lateral_accel_mps2);
  f("annotation_range_m", p.annotation_range_m);
}

template <class F>
void visit(LidarParams& p, F&& f) {
  f("rings", p.rings);
  f("elevation_min_deg", p.elevation_min_deg);
  f("elevation_max_deg", p.elevation_max_deg);
  f("azimuth_steps", p.azimuth_steps);
  f("start_azimuth_deg", p.start_azimuth_deg);
  f("sweep_duration_s", p.sweep_duration_s);
  f("simulate_rotation", p.simulate_rotation);
  f("max_range_m", p.max_range_m);
  f("range_noise_m", p.range_noise_m);
  f("dropout_prob", p.dropout_prob);
  f("detection_range_m", p.detection_range_m);
  f("intensity_scale", p.intensity_scale);
  f("intensity_noise_sd", p.intensity_noise_sd);
}

template <class F>
void visit(OutputParams& p, F&& f) {
  f("scenes", p.scenes);
  f("keyframes_per_scene", p.keyframes_per_scene);
  f("scene_names", p.scene_names);
  f("tables_only", p.tables_only);
  f("images", p.images);
  f("jpeg_quality", p.jpeg_quality);
  f("masks", p.masks);
  f("match_trainval_counts", p.match_trainval_counts);
  f("target_instances", p.target_instances);
  f("target_annotations", p.target_annotations);
}


// ---- begin: motion and annotation blocks (issue 9, issue 8 defect 2; motion_params.hpp)
template <class F>
void visit(MotionParams& p, F&& f) {
  f("car_moving_share", p.car_moving_share);
  f("truck_moving_share", p.truck_moving_share);
  f("motorcycle_moving_share", p.motorcycle_moving_share);
  f("bicycle_moving_share", p.bicycle_moving_share);
  f("pedestrian_moving_share", p.pedestrian_moving_share);
  f("vehicle_max_speed_mps", p.vehicle_max_speed_mps);
  f("vehicle_max_accel_mps2", p.vehicle_max_accel_mps2);
  f("vehicle_min_turn_radius_m", p.vehicle_min_turn_radius_m);
  f("cycle_max_speed_mps", p.cycle_max_speed_mps);
  f("pedestrian_max_speed_mps", p.pedestrian_max_speed_mps);
  f("pedestrian_max_accel_mps2", p.pedestrian_max_accel_mps2);
  f("pedestrian_max_turn_rate_dps", p.pedestrian_max_turn_rate_dps);
  f("speed_change_sd_mps", p.speed_change_sd_mps);
  f("lane_wander_sd_m", p.lane_wander_sd_m);
  f("lane_change_prob", p.lane_change_prob);
  f("pedestrian_heading_sd_dps", p.pedestrian_heading_sd_dps);
  f("pedestrian_speed_sd_mps", p.pedestrian_speed_sd_mps);
  f("pedestrian_pause_rate_hz", p.pedestrian_pause_rate_hz);
  f("pedestrian_turn_back_rate_hz", p.pedestrian_turn_back_rate_hz);
  f("pedestrian_group_prob", p.pedestrian_group_prob);
}

template <class F>
void visit(AnnotationParams& p, F&& f) {
  f("center_sd_m", p.center_sd_m);
  f("center_z_sd_m", p.center_z_sd_m);
  f("yaw_sd_deg", p.yaw_sd_deg);
  f("slack_min_m", p.slack_min_m);
  f("slack_max_m", p.slack_max_m);
  f("slack_top_max_m", p.slack_top_max_m);
  f("bottom_lift_max_m", p.bottom_lift_max_m);
}

void validate_motion_and_annotation(const GeneratorConfig& c, const std::string& file) {
  const MotionParams& m = c.motion;
  for (const auto& [key, v] : {std::pair{"car_moving_share", m.car_moving_share}, {"truck_moving_share", m.truck_moving_share},
                               {"motorcycle_moving_share", m.motorcycle_moving_share}, {"bicycle_moving_share", m.bicycle_moving_share},
                               {"pedestrian_moving_share", m.pedestrian_moving_share}, {"lane_change_prob", m.lane_change_prob},
                               {"pedestrian_group_prob", m.pedestrian_group_prob}})
    if (!(v >= 0.0 && v <= 1.0)) throw InputError(file, std::string("motion.") + key, "must be 0..1");
  for (const auto& [key, v] : {std::pair{"vehicle_max_speed_mps", m.vehicle_max_speed_mps}, {"vehicle_max_accel_mps2", m.vehicle_max_accel_mps2},
                               {"vehicle_min_turn_radius_m", m.vehicle_min_turn_radius_m}, {"cycle_max_speed_mps", m.cycle_max_speed_mps},
                               {"pedestrian_max_speed_mps", m.pedestrian_max_speed_mps}, {"pedestrian_max_accel_mps2", m.pedestrian_max_accel_mps2},
                               {"pedestrian_max_turn_rate_dps", m.pedestrian_max_turn_rate_dps}})
    if (!(v > 0.0)) throw InputError(file, std::string("motion.") + key, "must be > 0");
  for (const auto& [key, v] : {std::pair{"speed_change_sd_mps", m.speed_change_sd_mps}, {"lane_wander_sd_m", m.lane_wander_sd_m},
                               {"pedestrian_heading_sd_dps", m.pedestrian_heading_sd_dps}, {"pedestrian_speed_sd_mps", m.pedestrian_speed_sd_mps},
                               {"pedestrian_pause_rate_hz", m.pedestrian_pause_rate_hz}, {"pedestrian_turn_back_rate_hz", m.pedestrian_turn_back_rate_hz}})
    if (!(v >= 0.0)) throw InputError(file, std::string("motion.") + key, "must be >= 0");
  const AnnotationParams& a = c.annotation;
  for (const auto& [key, v] : {std::pair{"center_sd_m", a.center_sd_m}, {"center_z_sd_m", a.center_z_sd_m}, {"yaw_sd_deg", a.yaw_sd_deg},
                               {"slack_min_m", a.slack_min_m}, {"slack_max_m", a.slack_max_m}, {"slack_top_max_m", a.slack_top_max_m},
                               {"bottom_lift_max_m", a.bottom_lift_max_m}})
    if (!(v >= 0.0 && v <= 1.0)) throw InputError(file, std::string("annotation.") + key, "must be 0..1");
  if (a.slack_max_m < a.slack_min_m) throw InputError(file, "annotation.slack_max_m", "must be >= annotation.slack_min_m");
}
// ---- end: motion and annotation blocks

template <class T>
void read_block(const nlohmann::json& j, const char* name, T& params, const std::string& file) {
  const auto it = j.find(name);
  if (it == j.end()) return;
  BlockReader r(*it, file, name);
  visit(params, [&](const char* key, auto& v) { r.field(key, v); });
  r.finish();
}

template <class T>
nlohmann::json write_block(T params) {
  nlohmann::json j = nlohmann::json::object();
  visit(params, [&](const char* key, const auto& v) { j[key] = v; });
  return j;
}

void check(bool ok, const std::string& file, const std::string& where, const std::string& problem) {
  if (!ok) throw InputError(file, where, problem);
}

void validate(const GeneratorConfig& c, const std::string& file) {
  check(!c.preset.empty(), file, "preset", "missing preset name");
  check(c.output.scenes >= 1, file, "output.scenes", "must be >= 1");
  check(c.output.keyframes_per_scene >= 1, file, "output.keyframes_per_scene", "must be >= 1");
  check(c.output.scene_names == "val" || c.output.scene_names == "trainval", file, "output.scene_names",
        "must be \"val\" or \"trainval\"");
  check(c.output.jpeg_quality >= 0 && c.output.jpeg_quality <= 100, file, "output.jpeg_quality", "must be 0..100");
  check(c.output.target_instances >= 0, file, "output.target_instances", "must be >= 0");
  check(c.output.target_annotations >= 0, file, "output.target_annotations", "must be >= 0");
  check(c.output.tables_only || (c.output.target_instances == 0 && c.output.target_annotations == 0), file,
        c.output.target_instances ? "output.target_instances" : "output.target_annotations",
        "needs output.tables_only (data files would show dropped instances)");
  check(c.output.target_annotations == 0 || c.output.target_annotations >= c.output.target_instances, file,
        "output.target_annotations", "must be >= output.target_instances (every instance has an annotation)");
  check(c.world.vehicle_mix.size() == 6, file, "world.vehicle_mix", "needs 6 weights");
  check(c.world.max_lanes_per_direction >= 1, file, "world.max_lanes_per_direction", "must be >= 1");
  check(c.world.annotation_range_m > 0, file, "world.annotation_range_m", "must be > 0");
  check(c.lidar.rings >= 2 && c.lidar.rings <= 255, file, "lidar.rings", "must be 2..255");
  check(c.lidar.azimuth_steps >= 8, file, "lidar.azimuth_steps", "must be >= 8");
  check(c.lidar.max_range_m > 1, file, "lidar.max_range_m", "must be > 1");
  validate_motion_and_annotation(c, file);
}

}  // namespace

GeneratorConfig config_from_json(const nlohmann::json& j, const std::string& file) {
  GeneratorConfig c;
  BlockReader top(j, file, "");
  top.field("preset", c.preset);
  nlohmann::json ignored;
  for (const char* block : {"output", "world", "lidar", "motion", "annotation", "segmentor"}) top.field(block, ignored);
  top.finish();
  read_block(j, "output", c.output, file);
  read_block(j, "world", c.world, file);
  read_block(j, "lidar", c.lidar, file);
  read_block(j, "motion", c.motion, file);
  read_block(j, "annotation", c.annotation, file);
  if (j.contains("segmentor")) c.segmentor = j.at("segmentor");
  validate(c, file);
  return c;
}

nlohmann::json to_json(const GeneratorConfig& c) {
  nlohmann::json j;
  j["preset"] = c.preset;
  j["output"] = write_block(c.output);
  j["world"] = write_block(c.world);
  j["lidar"] = write_block(c.lidar);
  j["motion"] = write_block(c.motion);
  j["annotation"] = write_block(c.annotation);
  j["segmentor"] = c.segmentor;
  return j;
}

std::vector<std::string> builtin_preset_names() {
  std::vector<std::string> names;
  for (const auto& p : kEmbeddedPresets) names.emplace_back(p.name);
  return names;
}

GeneratorConfig builtin_preset(const std::string& name) {
  for (const auto& p : kEmbeddedPresets) {
    if (p.name == name) {
      const std::string file = "configs/presets/" + name + ".json";
      nlohmann::json j;
      try {
        j = nlohmann::json::parse(p.json);
      } catch (const nlohmann::json::exception& e) {
        throw InputError(file, "", std::string("malformed JSON: ") + e.what());
      }
      return config_from_json(j, file);
    }
  }
  std::string known;
  for (const auto& n : builtin_preset_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("", "--preset", "unknown preset '" + name + "' (known: " + known + ")");
}

GeneratorConfig load_preset_file(const std::string& path) {
  const std::string text = read_file(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, "", std::string("malformed JSON: ") + e.what());
  }
  return config_from_json(j, path);
}

}  // namespace sot::synth

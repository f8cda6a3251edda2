#pragma once
// Builds a one-sample devkit-format dataset from the real nuScenes keyframe of tests/data/real-frame
// (scene-0061, sample ca9a282c9e77460f8360f564131a8af5; CC BY-NC-SA 4.0, see its README). Tokens the
// frame does not give (scene, log, LiDAR sample_data, ego poses, calibrations, instances, annotations)
// are generated with sot::make_token("generated-...") and the log says so. Camera ego poses are
// recovered from lidar2cam, which includes the ego motion between the two timestamps:
// ego2global@cam = ego2global@lidar * lidar2ego * inverse(lidar2cam) * inverse(cam2ego).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "datasets/nuscenes/records.hpp"
#include "tests/support/frame_json.hpp"
#include "src/core/box.hpp"
#include "src/core/token.hpp"
#include "src/core/transform.hpp"

namespace sot::testing {

inline nlohmann::json real_frame_json() {
  return read_frame_json(std::string(SOTBENCH_TEST_DATA) + "/real-frame/frame.json");
}

inline void set_pose(const Transform& T, nuscenes::Vec3& t, nuscenes::Quat& q) {
  const Eigen::Quaterniond r(T.linear());
  t = {T.translation().x(), T.translation().y(), T.translation().z()};
  q = to_wxyz(r.normalized());
}

/// The real frame as Tables (links unresolved). `dataroot` must receive the sensor files: the
/// caller copies tests/data/real-frame/*.{pcd.bin,jpg} into dataroot/samples/<channel>/.
inline nuscenes::Tables real_frame_tables() {
  using namespace nuscenes;
  const auto f = real_frame_json();
  const auto gen = [](const std::string& what, std::uint64_t i = 0) { return make_token("generated-real-frame-" + what, i); };
  Tables t;
  t.log.push_back({gen("log"), "n015-2018-07-24-11-22-45+0800", "n015", "2018-07-24", "singapore-onenorth (tokens generated)"});
  const Token sample_token = *Token::parse(f["sample_token"].get<std::string>());
  const auto lidar_us = static_cast<std::int64_t>(std::llround(f["timestamp"].get<double>() * 1e6));
  Scene scene;
  scene.token = gen("scene");
  scene.name = "scene-0061";
  scene.description = "one keyframe of nuScenes v1.0-mini scene-0061";
  scene.log_token = t.log[0].token;
  scene.first_sample_token = scene.last_sample_token = sample_token;
  scene.nbr_samples = 1;
  t.scene.push_back(scene);
  Sample s;
  s.token = sample_token;
  s.timestamp = lidar_us;
  s.scene_token = scene.token;
  t.sample.push_back(s);

  const Transform ego2global = from_matrix(json_matrix4(f["ego2global"]));
  const Transform lidar2ego = from_matrix(json_matrix4(f["lidar"]["lidar2ego"]));
  auto add_sensor = [&](const std::string& channel, const std::string& modality, const Transform& sensor2ego,
                        const std::optional<Eigen::Matrix3d>& K, const Transform& ego_pose, std::int64_t ts,
                        const Token& sd_token, const std::string& file, int w, int h) {
    const std::uint64_t i = t.sensor.size();
    t.sensor.push_back({gen("sensor", i), channel, modality});
    CalibratedSensor cs;
    cs.token = gen("calibrated_sensor", i);
    cs.sensor_token = t.sensor.back().token;
    set_pose(sensor2ego, cs.translation, cs.rotation);
    cs.camera_intrinsic = K;
    t.calibrated_sensor.push_back(cs);
    EgoPose ep;
    ep.token = gen("ego_pose", i);
    ep.timestamp = ts;
    set_pose(ego_pose, ep.translation, ep.rotation);
    t.ego_pose.push_back(ep);
    SampleData sd;
    sd.token = sd_token;
    sd.sample_token = sample_token;
    sd.ego_pose_token = ep.token;
    sd.calibrated_sensor_token = cs.token;
    sd.timestamp = ts;
    sd.filename = "samples/" + channel + "/" + file;
    sd.fileformat = modality == "lidar" ? "pcd" : "jpg";
    sd.width = w;
    sd.height = h;
    sd.is_key_frame = true;
    t.sample_data.push_back(sd);
  };
  add_sensor("LIDAR_TOP", "lidar", lidar2ego, std::nullopt, ego2global, lidar_us, gen("sample_data_lidar"),
             f["lidar"]["file"].get<std::string>(), 0, 0);
  for (const auto& [channel, cam] : f["cameras"].items()) {
    const Transform cam2ego = from_matrix(json_matrix4(cam["cam2ego"]));
    const Transform lidar2cam = from_matrix(json_matrix4(cam["lidar2cam"]));
    const Transform ego2global_cam = ego2global * lidar2ego * lidar2cam.inverse() * cam2ego.inverse();
    Eigen::Matrix3d K;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) K(r, c) = cam["cam2img"][r][c].get<double>();
    add_sensor(channel, "camera", cam2ego, K, ego2global_cam,
               static_cast<std::int64_t>(std::llround(cam["timestamp"].get<double>() * 1e6)),
               *Token::parse(cam["sample_data_token"].get<std::string>()), cam["file"].get<std::string>(),
               cam["width"].get<int>(), cam["height"].get<int>());
  }

  // Categories: the detection labels of frame.json mapped to nuScenes names; -1 (ignored by the
  // detection benchmark) becomes movable_object.pushable_pullable.
  const std::vector<std::string> names = {"vehicle.car",  "vehicle.truck",        "vehicle.trailer",    "vehicle.bus.rigid",
                                          "vehicle.construction", "vehicle.bicycle", "vehicle.motorcycle",
                                          "human.pedestrian.adult", "movable_object.trafficcone", "movable_object.barrier",
                                          "movable_object.pushable_pullable"};
  for (std::size_t i = 0; i < names.size(); ++i) t.category.push_back({gen("category", i), names[i], "", std::nullopt});
  const Transform lidar2global = ego2global * lidar2ego;
  std::uint64_t k = 0;
  for (const auto& inst : f["instances"]) {
    const auto b = inst["bbox_3d"];
    const Eigen::Vector3d c_lidar(b[0].get<double>(), b[1].get<double>(), b[2].get<double>());
    const double yaw = b[6].get<double>();
    const Eigen::Vector3d heading = lidar2global.linear() * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0);
    const Box box = Box::from_yaw(lidar2global * c_lidar, Eigen::Vector3d(b[4].get<double>(), b[3].get<double>(), b[5].get<double>()),
                                  std::atan2(heading.y(), heading.x()));
    const int label = inst["bbox_label"].get<int>();
    Instance in;
    in.token = gen("instance", k);
    in.category_token = t.category[label < 0 ? names.size() - 1 : static_cast<std::size_t>(label)].token;
    in.nbr_annotations = 1;
    SampleAnnotation a;
    a.token = gen("sample_annotation", k);
    in.first_annotation_token = in.last_annotation_token = a.token;
    a.sample_token = sample_token;
    a.instance_token = in.token;
    a.visibility_token = "";
    a.translation = {box.center.x(), box.center.y(), box.center.z()};
    a.size = {box.wlh.x(), box.wlh.y(), box.wlh.z()};
    a.rotation = to_wxyz(box.orientation);
    a.num_lidar_pts = inst["num_lidar_pts"].get<int>();
    a.num_radar_pts = inst["num_radar_pts"].get<int>();
    t.instance.push_back(in);
    t.sample_annotation.push_back(a);
    ++k;
  }
  return t;
}

/// Writes the one-sample dataset (tables + the real sensor files) under dataroot as version `version`.
inline void copy_real_frame_files(const std::string& dataroot, const nuscenes::Tables& t) {
  namespace fs = std::filesystem;
  const std::string src = std::string(SOTBENCH_TEST_DATA) + "/real-frame/";
  for (const auto& sd : t.sample_data) {
    const fs::path dst = fs::path(dataroot) / sd.filename.str();
    fs::create_directories(dst.parent_path());
    fs::copy_file(src + dst.filename().string(), dst, fs::copy_options::overwrite_existing);
  }
}

}  // namespace sot::testing

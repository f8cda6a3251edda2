#include "datasets/synth/rig.hpp"

#include "datasets/nuscenes/dataset.hpp"
#include "datasets/synth/presets_embedded.hpp"
#include "src/core/error.hpp"
#include "src/core/transform.hpp"

namespace sot::synth {
namespace {

template <class T>
T get(const nlohmann::json& j, const char* key, const std::string& file, const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end()) throw InputError(file, where, std::string("missing field '") + key + "'");
  try {
    return it->get<T>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, where + "." + key, std::string("wrong type: ") + e.what());
  }
}

// The roof of the ego (a Renault Zoe with a roof rack): a flat ellipsoid just below the sensor.
// Its size is chosen so that the lowest rings hit it as often as in the real scan (rings 0-6
// mostly return points within 1 m; PROTOCOL section 1).
std::vector<Primitive> ego_body(const nuscenes::Vec3& lidar_t) {
  Primitive roof;
  roof.kind = Primitive::Kind::Ellipsoid;
  roof.pose = Transform::Identity();
  roof.pose.translation() = Eigen::Vector3d(lidar_t[0] - 0.15, lidar_t[1], lidar_t[2] - 0.58);
  roof.half_extents = Eigen::Vector3d(1.25, 0.80, 0.30);
  roof.reflectivity = 0.15f;
  Primitive rack;  // the sensor mount right under the head
  rack.kind = Primitive::Kind::Cylinder;
  rack.pose = Transform::Identity();
  rack.pose.translation() = Eigen::Vector3d(lidar_t[0], lidar_t[1], lidar_t[2] - 0.2);
  rack.half_extents = Eigen::Vector3d(0.09, 0.09, 0.1);
  rack.reflectivity = 0.25f;
  return {roof, rack};
}

}  // namespace

Rig rig_from_json(const nlohmann::json& j, const std::string& file) {
  Rig rig;
  const auto lidar = get<nlohmann::json>(j, "lidar_top", file, "");
  rig.lidar_translation = get<nuscenes::Vec3>(lidar, "translation", file, "lidar_top");
  rig.lidar_rotation = get<nuscenes::Quat>(lidar, "rotation", file, "lidar_top");
  const auto cams = get<nlohmann::json>(j, "cameras", file, "");
  for (std::size_t i = 0; i < cams.size(); ++i) {
    const auto& c = cams[i];
    const std::string where = "cameras[" + std::to_string(i) + "]";
    RigCamera cam;
    cam.channel = get<std::string>(c, "channel", file, where);
    if (i >= nuscenes::kCameraChannels.size() || cam.channel != nuscenes::kCameraChannels[i])
      throw InputError(file, where, "cameras must be listed in the order CAM_FRONT, CAM_FRONT_RIGHT, CAM_BACK_RIGHT, CAM_BACK, CAM_BACK_LEFT, CAM_FRONT_LEFT");
    cam.translation = get<nuscenes::Vec3>(c, "translation", file, where);
    cam.rotation = get<nuscenes::Quat>(c, "rotation", file, where);
    const auto k = get<std::vector<std::vector<double>>>(c, "intrinsic", file, where);
    if (k.size() != 3 || k[0].size() != 3 || k[1].size() != 3 || k[2].size() != 3)
      throw InputError(file, where + ".intrinsic", "expected a 3x3 matrix");
    for (int r = 0; r < 3; ++r)
      for (int col = 0; col < 3; ++col) cam.intrinsic(r, col) = k[r][col];
    cam.width = get<int>(c, "width", file, where);
    cam.height = get<int>(c, "height", file, where);
    cam.timestamp_offset_us = get<std::int64_t>(c, "timestamp_offset_us", file, where);
    rig.cameras.push_back(cam);
  }
  if (rig.cameras.size() != nuscenes::kCameraChannels.size()) throw InputError(file, "cameras", "expected 6 cameras");
  try {
    (void)quaternion_wxyz(rig.lidar_rotation);
    for (const auto& c : rig.cameras) (void)quaternion_wxyz(c.rotation);
  } catch (const std::invalid_argument& e) {
    throw InputError(file, "rotation", e.what());
  }
  rig.ego_body = ego_body(rig.lidar_translation);
  return rig;
}

const Rig& nuscenes_rig() {
  static const Rig rig = rig_from_json(nlohmann::json::parse(kEmbeddedRigJson), "configs/rig_nuscenes.json");
  return rig;
}

}  // namespace sot::synth

#include "datasets/synth/rig.hpp"

#include "datasets/nuscenes/protocol_data.hpp"
#include "datasets/synth/presets_embedded.hpp"
#include "src/core/error.hpp"
#include "src/core/params.hpp"
#include "src/core/transform.hpp"

namespace sot::synth {
namespace {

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
  const params::Value root(j, file);
  root.allow_only({"lidar_top", "cameras"});
  Rig rig;
  const params::Value lidar = root.at("lidar_top");
  lidar.allow_only({"translation", "rotation"});
  rig.lidar_translation = lidar.get<nuscenes::Vec3>("translation");
  rig.lidar_rotation = lidar.get<nuscenes::Quat>("rotation");
  const auto& channels = nuscenes::taxonomy().camera_channels;
  const params::Value cams = root.at("cameras");
  if (cams.size() != channels.size()) cams.fail("expected " + std::to_string(channels.size()) + " cameras, got " + std::to_string(cams.size()));
  for (std::size_t i = 0; i < cams.size(); ++i) {
    const params::Value c = cams.at(i);
    c.allow_only({"channel", "translation", "rotation", "intrinsic", "width", "height", "timestamp_offset_us"});
    RigCamera cam;
    cam.channel = c.get<std::string>("channel");
    if (cam.channel != channels[i])
      c.fail_at("channel", "\"" + cam.channel + "\" where the camera order (camera ids 0-5) has " + channels[i]);
    cam.translation = c.get<nuscenes::Vec3>("translation");
    cam.rotation = c.get<nuscenes::Quat>("rotation");
    const auto k = c.get<std::array<std::array<double, 3>, 3>>("intrinsic");
    for (int r = 0; r < 3; ++r)
      for (int col = 0; col < 3; ++col) cam.intrinsic(r, col) = k[static_cast<std::size_t>(r)][static_cast<std::size_t>(col)];
    cam.width = c.get<int>("width", params::Range::between(1, 100000));
    cam.height = c.get<int>("height", params::Range::between(1, 100000));
    cam.timestamp_offset_us = c.get<std::int64_t>("timestamp_offset_us");
    rig.cameras.push_back(cam);
  }
  try {
    (void)quaternion_wxyz(rig.lidar_rotation);
  } catch (const std::invalid_argument& e) {
    lidar.fail_at("rotation", e.what());
  }
  for (std::size_t i = 0; i < rig.cameras.size(); ++i) {
    try {
      (void)quaternion_wxyz(rig.cameras[i].rotation);
    } catch (const std::invalid_argument& e) {
      cams.at(i).fail_at("rotation", e.what());
    }
  }
  rig.ego_body = ego_body(rig.lidar_translation);
  return rig;
}

const Rig& nuscenes_rig() {
  static const Rig rig = rig_from_json(params::parse(kEmbeddedRigJson, "configs/rig_nuscenes.json"), "configs/rig_nuscenes.json");
  return rig;
}

}  // namespace sot::synth

#pragma once
// The sensor rig of the generated ego vehicle: the real nuScenes calibration (LIDAR_TOP and the six
// cameras of one real frame, configs/rig_nuscenes.json, embedded at build time), plus the shape of
// the ego's own body that the LiDAR sees (roof and roof rack).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "datasets/nuscenes/records.hpp"
#include "datasets/synth/shapes.hpp"

namespace sot::synth {

struct RigCamera {
  std::string channel;
  nuscenes::Vec3 translation{};       ///< camera -> ego
  nuscenes::Quat rotation{1, 0, 0, 0};
  Eigen::Matrix3d intrinsic = Eigen::Matrix3d::Identity();
  int width = 1600, height = 900;
  std::int64_t timestamp_offset_us = 0;  ///< camera timestamp minus the LIDAR_TOP timestamp of the same sample
};

struct Rig {
  nuscenes::Vec3 lidar_translation{};  ///< LIDAR_TOP -> ego
  nuscenes::Quat lidar_rotation{1, 0, 0, 0};
  std::vector<RigCamera> cameras;      ///< in the taxonomy's camera order (taxonomy().camera_channels)
  std::vector<Primitive> ego_body;     ///< the ego vehicle's roof as seen by the LiDAR, in the ego frame
};

/// Parses a rig file (format of configs/rig_nuscenes.json); `file` names it in errors.
Rig rig_from_json(const nlohmann::json& j, const std::string& file);
/// The embedded real rig (configs/rig_nuscenes.json).
const Rig& nuscenes_rig();

}  // namespace sot::synth

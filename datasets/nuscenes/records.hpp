#pragma once
// In-memory records of the nuScenes devkit tables (format v1.0), one struct per table.
// Tokens are 128-bit keys; after loading, every link is also resolved to an index into the
// target table (`*_index`, -1 for an empty link), so no lookup by token is needed afterwards.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "src/core/compact_string.hpp"
#include "src/core/token.hpp"

namespace sot::nuscenes {

using Vec3 = std::array<double, 3>;
using Quat = std::array<double, 4>;  ///< [w, x, y, z]
using Index = std::int32_t;          ///< index into a table; -1 = none
inline constexpr Index kNone = -1;

struct Log {
  Token token;
  std::string logfile, vehicle, date_captured, location;
};

struct Scene {
  Token token;
  std::string name, description;
  Token log_token, first_sample_token, last_sample_token;
  int nbr_samples = 0;
  Index log_index = kNone, first_sample_index = kNone, last_sample_index = kNone;
};

struct Sample {
  Token token;
  std::int64_t timestamp = 0;  ///< Unix microseconds
  Token scene_token, prev, next;
  Index scene_index = kNone, prev_index = kNone, next_index = kNone;
};

struct Sensor {
  Token token;
  std::string channel;   ///< e.g. LIDAR_TOP, CAM_FRONT
  std::string modality;  ///< lidar, camera, radar
};

struct CalibratedSensor {
  Token token;
  Token sensor_token;
  Vec3 translation{};  ///< sensor -> ego
  Quat rotation{1, 0, 0, 0};
  std::optional<Eigen::Matrix3d> camera_intrinsic;  ///< empty ([]) for non-camera sensors
  Index sensor_index = kNone;
};

struct EgoPose {
  Token token;
  std::int64_t timestamp = 0;
  Vec3 translation{};  ///< ego -> global
  Quat rotation{1, 0, 0, 0};
};

struct SampleData {
  Token token;
  Token sample_token, ego_pose_token, calibrated_sensor_token, prev, next;
  std::int64_t timestamp = 0;
  CompactString filename;    ///< relative to dataroot
  CompactString fileformat;  ///< "pcd", "jpg"
  int width = 0, height = 0;
  bool is_key_frame = false;
  Index sample_index = kNone, ego_pose_index = kNone, calibrated_sensor_index = kNone, prev_index = kNone,
        next_index = kNone;
};

struct Category {
  Token token;
  std::string name, description;
  std::optional<int> index;  ///< the optional "index" field of newer devkit releases
};

struct Attribute {
  Token token;
  std::string name, description;
};

struct Visibility {
  std::string token;  ///< "1".."4" (not a 32-hex token)
  std::string level, description;
};

struct Instance {
  Token token;
  Token category_token, first_annotation_token, last_annotation_token;
  int nbr_annotations = 0;
  Index category_index = kNone, first_annotation_index = kNone, last_annotation_index = kNone;
};

struct SampleAnnotation {
  Token token;
  Token sample_token, instance_token, prev, next;
  std::vector<Token> attribute_tokens;
  CompactString visibility_token;  ///< "1".."4", or "" when absent
  Vec3 translation{};            ///< global box centre
  Vec3 size{};                   ///< [w, l, h]
  Quat rotation{1, 0, 0, 0};     ///< box -> global
  int num_lidar_pts = 0, num_radar_pts = 0;
  Index sample_index = kNone, instance_index = kNone, prev_index = kNone, next_index = kNone;
};

/// All tables of one version folder. Tables are kept in file order.
struct Tables {
  std::vector<Log> log;
  std::vector<Scene> scene;
  std::vector<Sample> sample;
  std::vector<Sensor> sensor;
  std::vector<CalibratedSensor> calibrated_sensor;
  std::vector<EgoPose> ego_pose;
  std::vector<SampleData> sample_data;
  std::vector<Category> category;
  std::vector<Attribute> attribute;    ///< optional table
  std::vector<Visibility> visibility;  ///< optional table
  std::vector<Instance> instance;
  std::vector<SampleAnnotation> sample_annotation;
};

}  // namespace sot::nuscenes

#pragma once
// Generation of one scene: its world, the LiDAR scans, camera masks and images of every keyframe,
// and its table records (scene, samples, sample_data with their ego poses, calibrated sensors,
// instances and annotations). Used by generate_dataset; scenes are independent of each other.
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "datasets/nuscenes/records.hpp"
#include "datasets/synth/box_fit.hpp"
#include "datasets/synth/config.hpp"
#include "datasets/synth/generator.hpp"
#include "datasets/synth/lidar.hpp"
#include "datasets/synth/realism.hpp"
#include "datasets/synth/rig.hpp"

namespace sot::synth {

/// Deterministic tokens: one namespace per (preset, seed, table).
class TokenSpace {
 public:
  TokenSpace(const std::string& preset, std::uint64_t seed);
  Token operator()(const std::string& table, std::uint64_t scene, std::uint64_t local) const;

 private:
  std::string prefix_;
};

/// Sensor channels written: LIDAR_TOP, the six cameras and, for table-only presets, the five radars.
struct SensorSet {
  std::vector<nuscenes::Sensor> sensors;  ///< [0] = LIDAR_TOP, [1..6] = cameras in the taxonomy's camera order, then radars
};

/// Records shared by every scene (category, attribute, visibility, sensor tables).
struct SharedRecords {
  SensorSet sensors;
  std::map<std::string, Token> category_token;   ///< nuScenes name -> token
  std::map<std::string, Token> attribute_token;  ///< attribute name -> token
};

struct SceneJob {
  int index = 0;             ///< scene index in the dataset
  std::string name;          ///< official scene name
  Token log_token;
  std::string logfile;
  int keyframes = 40;
  std::int64_t start_us = 0; ///< timestamp of the first keyframe [us]
  int extra_lidar_sweeps = 0;  ///< table-only: LIDAR_TOP sweeps after the last keyframe (to match the real counts)
};

struct SceneResult {
  nuscenes::Tables tables;  ///< scene, sample, sample_data, ego_pose, calibrated_sensor, instance, sample_annotation
  ScanStatistics scan;
  ScalingSensitivity box_scaling;  ///< points in the annotation boxes at scale 1, 0.999, 1.001
  StageTimes times;
  /// The mask sets written, one per output.segmentor_sizes entry in its order (empty: no masks).
  std::vector<MaskSetStatistics> mask_sets;
};

class SceneGenerator {
 public:
  SceneGenerator(const GeneratorConfig& config, const GenerationOptions& options, const SharedRecords& shared);
  SceneResult run(const SceneJob& job) const;

 private:
  const GeneratorConfig& config_;
  const GenerationOptions& options_;
  const SharedRecords& shared_;
  const Rig& rig_;
  LidarSimulator lidar_;
  TokenSpace tokens_;
  bool images_ = true;
  std::vector<std::pair<int, int>> segmentor_sizes_;  ///< output.segmentor_sizes as (width, height)
};

}  // namespace sot::synth

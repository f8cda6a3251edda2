#pragma once
// The stage contract between a dataset reader and what runs on its keyframes (the virtual-cue
// generator, a tracker): one keyframe as a dataset-independent Frame, and the first box of a
// tracklet given to a tracker separately. A Frame carries no ground truth: the annotation boxes
// stay with the evaluation engine (eval/ground_truth.hpp), so a tracker cannot read them.
//
// Frames of the reference protocol: the sample's LIDAR_TOP keyframe alone, no sweeps (PROTOCOL.md
// section 2), and the six cameras of the MVCTrack release (section 5).
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "src/core/box.hpp"
#include "src/core/content_hash.hpp"
#include "src/core/point_cloud.hpp"
#include "src/core/token.hpp"
#include "src/core/transform.hpp"

namespace sot::contracts {

/// Where a point of Frame::points comes from. Trackers may ignore it (they see xyz only); the cue
/// generator appends `cue` points after the raw ones.
enum class PointSource : std::uint8_t { raw = 0, cue = 1 };

/// One camera image of the keyframe, with everything needed to project into it.
struct CameraView {
  std::string channel;                 ///< CAM_FRONT, ...
  Token sample_data_token;             ///< the camera's keyframe sample_data
  std::int64_t timestamp = 0;          ///< camera timestamp [us] (differs from the LiDAR's)
  Eigen::Matrix3d intrinsic = Eigen::Matrix3d::Identity();  ///< pixels from camera coordinates
  Transform sensor2ego = Transform::Identity();   ///< camera -> ego (calibrated_sensor)
  Transform ego2global = Transform::Identity();   ///< ego pose at the camera timestamp
  int width = 0, height = 0;           ///< image size [px]
  std::string image_path;              ///< absolute path of the image file
  std::string mask_path;               ///< absolute path of its instance-mask file (may not exist)

  /// camera -> global: ego2global * sensor2ego.
  Transform camera2global() const { return sensor_to_global(ego2global, sensor2ego); }
};

struct Frame {
  Token sample_token;          ///< the keyframe (nuScenes sample)
  Token lidar_token;           ///< its LIDAR_TOP sample_data
  std::int64_t timestamp = 0;  ///< LiDAR timestamp [us]
  std::string lidar_path;      ///< absolute path of the scan
  Transform lidar2ego = Transform::Identity();   ///< LiDAR -> ego (calibrated_sensor)
  Transform ego2global = Transform::Identity();  ///< ego pose at the LiDAR timestamp

  /// The raw scan as read, in the LiDAR sensor frame (what the cue generator projects).
  PointCloud sensor_points;
  /// Every point a tracker sees, in the global frame: the raw points (sensor_points moved by
  /// lidar2global(), same order) followed by any virtual cues.
  PointCloud points;
  /// Per point of `points`: raw or cue. Always points.size() long.
  std::vector<PointSource> source;

  /// The cameras that have a keyframe, in the reader's camera order (for nuScenes the release's
  /// camera ids 0-5, datasets/nuscenes taxonomy().camera_channels); a camera without a keyframe is left out.
  std::vector<CameraView> cameras;

  Transform lidar2global() const { return sensor_to_global(ego2global, lidar2ego); }
  std::size_t num_points() const { return static_cast<std::size_t>(points.size()); }
  /// Points whose source is `cue`.
  std::size_t num_cues() const;
  /// Appends cue points (global frame) to `points`, marking them `cue`. Intensity and ring are
  /// dropped from `points` (cues have none), as PointCloud::append does.
  void append_cues(const Eigen::Matrix3Xd& global_xyz);
};

/// The one hash of a frame's inputs apart from its files, for every cache key: the sample and
/// LiDAR tokens, the timestamp, the LiDAR geometry, and per camera its channel, token, timestamp,
/// intrinsics, geometry and size. Files are keyed by their content, never by where they are (a
/// copied dataset hits the same entries): whoever reads them adds it (the cue cache the scan read,
/// the track cache the scan file's bytes, both the masks' fingerprint).
Hash128 frame_inputs_hash(const Frame& frame);

/// Builds a frame's points from its raw scan: sensor_points = raw, points = raw moved by
/// lidar2global(), every source raw.
void set_raw_points(Frame& frame, PointCloud raw_sensor_frame);

/// What a tracker is given once, before the frames: the tracklet and its first box (ground truth
/// of frame 0, the protocol's initialisation). The box size stays this one (PROTOCOL.md section 3).
struct FirstBox {
  Token tracklet;        ///< instance token
  std::string category;  ///< tracking category: Car, Pedestrian, ...
  Token sample;          ///< sample of the first frame
  Box box;               ///< global frame
};

}  // namespace sot::contracts

#pragma once
// The MVCP virtual-cue generator of one keyframe (paper section "Multimodal-guided Virtual Cues
// Projection", Eq. 1-6; PROTOCOL.md section 5): raw points projected into each camera, owned by
// the first mask (file order) that covers their pixel; per mask, pixels drawn uniformly without
// replacement, each given a camera depth by the association, lifted with the inverse intrinsics
// and carried back to the lidar and global frames exactly as the raw points.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "src/contracts/frame.hpp"
#include "src/cues/config.hpp"
#include "src/masks/mask_file.hpp"

namespace sot::cues {

/// One virtual point with its provenance (trackers use xyz only).
struct Cue {
  Eigen::Vector3d lidar_xyz = Eigen::Vector3d::Zero();   ///< lidar frame [m]
  Eigen::Vector3d global_xyz = Eigen::Vector3d::Zero();  ///< global frame [m]
  int camera = 0;        ///< index into Frame::cameras
  int mask = 0;          ///< instance index in the camera's mask file
  int source_point = 0;  ///< scan column whose depth the cue took
  int px = 0, py = 0;    ///< the drawn pixel, at the masks' resolution
  float depth = 0;       ///< camera depth [m]
};

/// One mask that passed the score and class filters.
struct MaskSummary {
  int camera = 0, mask = 0;
  std::string label;
  float score = 0;
  int lidar_points = 0;  ///< projected scan points the mask owns
  double range_m = 0;    ///< their mean camera depth (0 without points)
  int cues = 0;
  std::string annotation;  ///< the mask file's sample_annotation token of the object ("" = unknown); for measuring only
};

/// A raw point owned by a mask (the release's "real points"); a point owned in two cameras
/// appears once per camera.
struct ForegroundPoint {
  int scan_index = 0;  ///< column of the scan
  int camera = 0, mask = 0;
};

struct CueSet {
  std::vector<Cue> cues;            ///< camera by camera, mask by mask, in draw order
  std::vector<MaskSummary> masks;   ///< camera by camera, in file order
  std::vector<ForegroundPoint> foreground;  ///< camera by camera, mask by mask, in scan order
  /// Virtual points from files (virtual_points.hpp) whose keyframe had no file, when the source says
  /// so: no cues, counted by whoever adds them (never cached).
  bool without_file = false;
  std::size_t masks_with_lidar() const;
  Eigen::Matrix3Xd global_xyz() const;
  Eigen::Matrix3Xd lidar_xyz() const;
};

/// Generates the cues of `frame` (its sensor_points are the scan). `masks[c]` holds the masks of
/// frame.cameras[c] (an empty MaskFile, width 0, for a camera without masks); a mask file whose
/// size differs from the camera's is projected into with intrinsics scaled to its size.
/// Throws std::invalid_argument when masks.size() != frame.cameras.size().
CueSet generate_cues(const contracts::Frame& frame, const std::vector<masks::MaskFile>& masks, const CueConfig& config);

/// Appends the cues' global xyz to frame.points, flagged as cues.
void append_cues(contracts::Frame& frame, const CueSet& cues);

/// The 64-bit seed of the draws of one mask: config seed, LiDAR sample_data token, camera channel
/// and mask index, mixed (so the draws do not depend on threads or keyframe order).
std::uint64_t mask_seed(std::uint64_t seed, const Token& lidar_token, const std::string& channel, int mask);

}  // namespace sot::cues

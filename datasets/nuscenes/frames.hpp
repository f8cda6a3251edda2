#pragma once
// The nuScenes side of the Frame contract (src/contracts/frame.hpp): a sample's keyframe as the
// dataset-independent Frame a cue generator or tracker sees (no ground truth in it). The ground
// truth stays with the tracklets (src/contracts/dataset.hpp).
#include "datasets/nuscenes/dataset.hpp"
#include "datasets/nuscenes/keyframes.hpp"
#include "src/contracts/frame.hpp"

namespace sot::nuscenes {

struct FrameOptions {
  bool load_points = true;  ///< read the scan (false: poses, cameras and paths only)
};

/// A sample's keyframe (sample_keyframe) as a Frame: its LIDAR_TOP scan (sensor frame and global frame, via the
/// scan's own calibrated_sensor and ego_pose), the cameras of taxonomy().camera_channels that have a keyframe
/// (intrinsics, camera -> ego, ego pose at the camera's timestamp, image size, image and mask
/// paths). Throws InputError naming the scan file and its sample_data token for a missing or
/// corrupt scan, and the calibrated_sensor for a camera without intrinsics.
contracts::Frame make_frame(const Dataset& dataset, const KeyframeRefs& frame, const FrameOptions& options = {});


}  // namespace sot::nuscenes

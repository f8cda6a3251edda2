#pragma once
// The nuScenes side of the stage contracts (src/contracts/frame.hpp): a tracklet frame as the
// dataset-independent Frame a cue generator or tracker sees (no ground truth in it), and a
// tracklet's first box, given to a tracker separately. The ground truth stays with the engine
// (eval/tracklet_adapter.hpp).
#include "datasets/nuscenes/dataset.hpp"
#include "datasets/nuscenes/tracklets.hpp"
#include "src/contracts/frame.hpp"

namespace sot::nuscenes {

struct FrameOptions {
  bool load_points = true;  ///< read the scan (false: poses, cameras and paths only)
};

/// The keyframe of a tracklet frame: its LIDAR_TOP scan (sensor frame and global frame, via the
/// scan's own calibrated_sensor and ego_pose), the cameras of taxonomy().camera_channels that have a keyframe
/// (intrinsics, camera -> ego, ego pose at the camera's timestamp, image size, image and mask
/// paths). Throws InputError naming the scan file and its sample_data token for a missing or
/// corrupt scan, and the calibrated_sensor for a camera without intrinsics.
contracts::Frame make_frame(const Dataset& dataset, const TrackletFrame& frame, const FrameOptions& options = {});

/// The tracker's initialisation: frame 0's box of the tracklet.
contracts::FirstBox first_box(const Tracklet& tracklet);

}  // namespace sot::nuscenes

#pragma once
// Tracklets of the reference SOT protocol (Open3DSOT / P2P; PROTOCOL section 2): one tracklet per
// instance of a tracking category whose FIRST annotation lies in a selected scene and has
// num_lidar_pts >= 1; frames follow first_annotation_token then `next` to the end (keyframes
// only), later frames with 0 points included.
#include <array>
#include <map>
#include <string>
#include <vector>

#include "datasets/nuscenes/dataset.hpp"
#include "datasets/nuscenes/protocol_data.hpp"
#include "src/contracts/dataset.hpp"
#include "src/core/box.hpp"

namespace sot::nuscenes {

// The tracklets, their frames and the fingerprint are the dataset contract's (src/contracts/dataset.hpp);
// a frame's `keyframe` is the index of its sample.
using contracts::Tracklet;
using contracts::TrackletFrame;

/// Which scenes are evaluated: a named split from the official lists, all scenes, or a user list.
struct SceneSelection {
  std::string split = "val";             ///< a key of splits.json, "all", or "custom"
  std::vector<std::string> scene_names;  ///< used when split == "custom"
};

struct TrackletRule {
  int min_first_frame_points = 1;  ///< first annotation must have num_lidar_pts >= this
  std::string description() const;
};

using contracts::CategoryCount;
using contracts::ProtocolFingerprint;
using contracts::TrackletSet;

/// The scene names a selection stands for. Throws InputError for an unknown split name.
std::vector<std::string> selected_scene_names(const SceneSelection& selection, const Dataset& dataset);

/// Builds the tracklets of the given categories (tracking-category names, e.g. {"Car"}; empty =
/// all seven). Throws InputError for an unknown split or category or a scene name not in the data
/// (for a custom list).
TrackletSet build_tracklets(const Dataset& dataset, const SceneSelection& selection,
                            const std::vector<std::string>& categories = {}, const TrackletRule& rule = {});

struct CloudOptions {
  /// P2P's GT-dependent pre-crop: keep only points strictly inside the axis-aligned bounds of the
  /// frame's GT box corners, enlarged by gt_crop_offset on every side. Off by default.
  bool gt_crop = false;
  double gt_crop_offset = 10.0;  ///< [m]
};

/// A frame's point cloud: its sample's LIDAR_TOP keyframe alone (no sweeps), moved
/// sensor -> ego -> global (PROTOCOL section 2).
PointCloud load_frame_cloud(const Dataset& dataset, const TrackletFrame& frame, const CloudOptions& options = {});

}  // namespace sot::nuscenes

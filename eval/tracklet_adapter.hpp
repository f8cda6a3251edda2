#pragma once
// The thin adapter from a dataset's tracklets (the dataset contract, src/contracts/dataset.hpp) to the engine's
// plain ground-truth records. The engine itself never sees the dataset.
#include <string>
#include <vector>

#include "src/contracts/dataset.hpp"
#include "eval/ground_truth.hpp"

namespace sot::eval {

/// Copies the tracklets: GT boxes, num_lidar_pts, scene, initial range = the first frame's
/// ego_distance. `categories` gives the column order (every tracklet's category must be in it);
/// `protocol_lines` are the dataset fingerprint lines printed at the top of every report.
GroundTruth ground_truth_from(const contracts::TrackletSet& set, const std::vector<std::string>& categories,
                              std::vector<std::string> protocol_lines);
/// One tracklet, as ground_truth_from copies it.
GtTracklet gt_tracklet_of(const contracts::Tracklet& t);

}  // namespace sot::eval

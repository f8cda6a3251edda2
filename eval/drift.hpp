#pragma once
// Drift diagnostics of closed-loop runs: how a run's error grows with the frame index, apart for
// static and moving tracklets, and whether it pushes objects that stand still (the mean signed
// error along the heading and of the yaw on static tracklets). A tracker that re-centres on the
// object keeps them flat; one whose errors add up frame after frame does not, whatever its Success.
// The engine computes them for every run of every report (tracker, floor or a user's records).
#include <string>
#include <vector>

#include "eval/ground_truth.hpp"
#include "eval/overlap.hpp"
#include "src/contracts/records.hpp"

namespace sot::eval {

/// A tracklet is static when every GT centre lies within `threshold_m` of its first GT centre in
/// bird's-eye view (Breakdowns::static_threshold_m, 0.5 m by default), else moving.
bool is_static_tracklet(const GtTracklet& tracklet, double threshold_m);

enum Motion { kStatic = 0, kMoving = 1 };
inline const char* motion_name(int m) { return m == kStatic ? "static" : "moving"; }

/// Absolute errors of a set of frames.
struct DriftCell {
  long frames = 0;
  double center_mean_m = 0, center_median_m = 0;  ///< centre error (the report's error mode)
  double yaw_mean_deg = 0, yaw_median_deg = 0;    ///< |yaw error|, wrapped to [0, 180]
};

struct DriftRun {
  int run = -1;  ///< index into EvalResult::runs
  /// [motion][k]: the frames with index k in their tracklet (k = 0, the given box, stays empty).
  std::vector<DriftCell> by_frame[2];
  DriftCell all[2];  ///< [motion]: every frame after the first
  /// Static tracklets, every frame after the first: the mean signed error along the GT heading
  /// (bird's-eye; > 0 = ahead of the object) and the mean signed yaw error (pred - GT, wrapped).
  double static_along_heading_mean_m = 0, static_yaw_signed_mean_deg = 0;
};

struct DriftReport {
  double threshold_m = 0.5;
  int tracklets[2] = {0, 0};  ///< [motion], of the categories the runs are scored on
  int max_frame = 0;          ///< the largest frame index of any tracklet
  std::vector<DriftRun> runs;
};

/// The drift of one run from its records (`slot`: the record of every flat GT frame, nullptr =
/// none: first frames and missing frames are left out) over the frames of covered categories;
/// `max_frame` is the largest frame index of any tracklet (DriftReport::max_frame).
DriftRun drift_of_run(const GroundTruthIndex& gt, const std::vector<const contracts::TrackRecord*>& slot,
                      const std::vector<bool>& covered, const std::vector<char>& tracklet_static, int max_frame,
                      ErrorMode mode);

/// Frame indices shown in the report's table (every index is in the JSON and the CSV).
std::vector<int> drift_table_frames(int max_frame);

}  // namespace sot::eval

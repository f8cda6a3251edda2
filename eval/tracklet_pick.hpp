#pragma once
// Which tracklets a picture of runs shows (`sotbench render-tracklets --pick N`) and which of
// their frames: a deterministic rule over the engine's per-tracklet Success, so the same run
// folder always gives the same picture.
#include <cstddef>
#include <string>
#include <vector>

namespace sot::eval {

/// A tracklet the picture could show.
struct PickCandidate {
  std::string token;            ///< instance token (ties are broken by it, ascending)
  double mean_gt_points = 0;    ///< mean over its frames of the annotations' num_lidar_pts
  std::vector<double> success;  ///< per-tracklet Success (AUC x 100) of each compared run, >= 1 entry (NaN: none)
};

/// Below this mean of GT-box points a tracklet is sparse (the paper's Fig. 1 first bin, < 50).
inline constexpr double kSparseMeanPoints = 50.0;
/// Runs whose Success differs by at least this much [Success points] differ.
inline constexpr double kDifferentSuccess = 1.0;

/// How much the runs differ on a tracklet: |Success of run 0 - Success of run 1| with two or more
/// runs (the first two), 100 - Success with one run (how badly it tracks); 0 when a Success is
/// not a number (a run without records of the tracklet's category).
double pick_difference(const PickCandidate& c);

/// The indices of the n tracklets to show, in the order shown. Three tiers: sparse tracklets
/// (mean GT-box points < kSparseMeanPoints) on which the runs differ (pick_difference >=
/// kDifferentSuccess), then the other tracklets on which they differ, then the rest; within a tier
/// the largest difference first, ties by token. Fewer than n when there are fewer candidates.
std::vector<std::size_t> pick_tracklets(const std::vector<PickCandidate>& candidates, std::size_t n);

/// The frames of a tracklet of `frames` frames that k panels show, spread evenly from the first
/// to the last: round(i (frames - 1) / (k - 1)) for i = 0..k-1; every frame when frames <= k; the
/// last frame when k == 1. Ascending, no repeats.
std::vector<int> spread_frames(int frames, int k);

}  // namespace sot::eval

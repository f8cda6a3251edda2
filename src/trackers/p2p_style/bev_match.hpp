#pragma once
// The correlation step of `p2p-style`: the previous frame's target template and the current
// frame's search region, both already expressed in the reference box's frame, rasterised to
// bird's-eye maps on one grid and matched with OpenCV's normalised cross-correlation
// (cv::matchTemplate, TM_CCOEFF_NORMED), optionally over a few template rotations. The peak is
// refined to a fraction of a cell by a parabola through it and its neighbours on each axis.
//
// Grid: cell (i, j) is centred at x = (i - (cols - 1) / 2) * cell, y = (j - (rows - 1) / 2) * cell,
// so the template at zero displacement sits exactly in the middle of the search map.
#include <vector>

#include <Eigen/Core>

namespace sot::trackers::p2p {

/// What a cell of the bird's-eye maps holds.
enum class BevFeature {
  occupancy,  ///< points in the cell (capped), blurred
  height,     ///< highest point of the cell above the region's floor, as a share of the region's height
  both,       ///< the two as two channels
};

/// How a template window is scored against the search map (OpenCV's names).
enum class BevScore {
  ccorr_normed,   ///< sum(T S) / sqrt(sum T^2 sum S^2): rewards overlap, penalises extra points
  ccoeff_normed,  ///< the same with each window's mean taken out first
};

struct BevMatchConfig {
  double cell_m = 0.15;           ///< [m] cell size of both maps
  BevScore score = BevScore::ccorr_normed;
  BevFeature feature = BevFeature::both;
  int occupancy_cap = 4;          ///< points counted per cell at most
  double blur_cells = 1.0;        ///< [cells] Gaussian sigma applied to both maps (0: none)
  double prior_weight = 0.0;      ///< score lost per metre between a candidate and prior_offset
  double stay_margin = 0.0;       ///< the peak must beat the score at prior_offset by this, else prior_offset is kept
  double static_margin = 0.0;     ///< the peak must beat the score at static_offset by this, else static_offset is kept (checked first)
  std::vector<double> yaw_offsets{0.0};  ///< [rad] template rotations tried (about the box centre)
};

/// The search map's extent: half sizes of the crop in the reference box frame [m].
struct SearchExtent {
  double half_x = 4.8, half_y = 4.8;  ///< [m] along the box length / width
  double z_lo = -1.5, z_hi = 1.5;     ///< [m] the crop's vertical range (height feature)
};

struct BevMatch {
  bool found = false;       ///< false: a map was empty or flat (no correlation)
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();  ///< [m] template displacement, reference box frame
  double yaw = 0.0;         ///< [rad] the rotation of the best template
  double score = 0.0;       ///< its correlation, -1..1 (before the prior penalty)
};

/// A template and the weight of its correlation map in the combined score.
struct WeightedTemplate {
  const Eigen::Matrix3Xf* points = nullptr;  ///< 3 x N, reference box frame
  double weight = 1.0;
};

/// Matches several templates of one target at once: their correlation maps, weighted, summed
/// (weights summing to 1 keep the score in -1..1). Templates without points are skipped.
BevMatch match_bev(const std::vector<WeightedTemplate>& templates, const Eigen::Vector2d& template_half,
                   const Eigen::Matrix3Xf& search_points, const SearchExtent& extent,
                   const BevMatchConfig& config, const Eigen::Vector2d& prior_offset = Eigen::Vector2d::Zero(),
                   const Eigen::Vector2d* static_offset = nullptr);

/// Matches `template_points` (3 x N, the target in the previous frame, reference box frame; the
/// template window is the rectangle of half sizes `template_half` [m], grown to hold every
/// rotation) against `search_points` (3 x M, the current frame's crop, same frame).
/// `prior_offset` is where the motion prior expects the target, `static_offset` (optional) where a
/// standing target is [m]. The template window is clipped to leave at least one cell of play on
/// each side of the search map.
BevMatch match_bev(const Eigen::Matrix3Xf& template_points, const Eigen::Vector2d& template_half,
                   const Eigen::Matrix3Xf& search_points, const SearchExtent& extent,
                   const BevMatchConfig& config, const Eigen::Vector2d& prior_offset = Eigen::Vector2d::Zero(),
                   const Eigen::Vector2d* static_offset = nullptr);

}  // namespace sot::trackers::p2p

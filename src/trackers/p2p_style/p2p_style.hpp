#pragma once
// `p2p-style`: the paper's baseline (P2P, Nie et al. 2024) re-created without learning. It is NOT
// the trained P2P: no network, no weights; only P2P's inputs and geometry (README.md here).
//
// Per frame t (reference box B = the box of frame t-1 the runner chose):
//   1. crop frame t-1's points (kept from the last call) and frame t's points in B's frame to the
//      category's search region (PROTOCOL section 4, strict inequalities);
//   2. the template = frame t-1's points inside B (enlarged by a margin); rasterise it and frame
//      t's crop to bird's-eye occupancy / height maps (bev_match.hpp);
//   3. the target's translation = the correlation peak of the template over the search map,
//      refined below a cell; optionally over a few template rotations (yaw search);
//   4. z shift = median height of frame t's points inside the moved box minus the template's;
//      yaw kept (B's yaw: the first frame's, as P2P does on nuScenes) unless the yaw search is on;
//   5. too few points (in the template, the crop or the moved box), no peak or a weak one: the
//      motion prior (the tracker's own last step, damped; standing still before it has one);
//   6. a box that moved (by the match or the motion prior) is re-centred on frame t's points
//      inside it (covering_shift.hpp), which keeps a prior that runs ahead of or behind a sparse
//      target on it. A box standing still is never re-centred. Never NaN.
#include <array>
#include <string>

#include <Eigen/Core>

#include "src/core/params.hpp"
#include "src/trackers/p2p_style/bev_match.hpp"
#include "src/trackers/start_gate.hpp"
#include "src/trackers/tracker.hpp"

namespace sot::trackers {

/// One category's search region and grid.
struct P2PStyleRegion {
  std::array<double, 3> half_extent_m{4.8, 4.8, 1.5};  ///< [m] crop (-x, x) x (-y, y) x (-z, z) in the reference box frame
  double cell_m = 0.15;                                ///< [m] bird's-eye cell size
  int min_points = 0;                                  ///< this category's min_points (0: P2PStyleParams::min_points)
};

/// Search regions per tracking category (PROTOCOL section 4; Bicycle and Motorcycle: our choice).
struct P2PStyleRegions {
  P2PStyleRegion car{{4.8, 4.8, 1.5}, 0.1};
  /// A pedestrian holds a tenth of a car's points at the same range: 10, not Car's 50.
  P2PStyleRegion pedestrian{{1.92, 1.92, 1.5}, 0.06, 10};
  P2PStyleRegion truck{{9.6, 9.6, 3.0}, 0.3};
  P2PStyleRegion trailer{{9.6, 9.6, 3.0}, 0.3};
  P2PStyleRegion bus{{9.6, 9.6, 3.0}, 0.3};
  /// Not in P2P's nuScenes configs: Car's region, since bicycles and motorcycles reach car speeds
  /// (4 m per 0.5 s keyframe step at 8 m/s, beyond Pedestrian's 1.92 m).
  P2PStyleRegion bicycle{{4.8, 4.8, 1.5}, 0.15};
  P2PStyleRegion motorcycle{{4.8, 4.8, 1.5}, 0.15};

  /// The region of a tracking category; nullptr for an unknown one.
  const P2PStyleRegion* find(const std::string& category) const;
};

struct P2PStyleParams {
  std::string feature = "both";      ///< occupancy | height | both (two channels)
  std::string score = "ccorr_normed";  ///< ccorr_normed | ccoeff_normed (cv::matchTemplate's measure)
  double ground_clearance_m = 0.3;   ///< [m] points lower than this above the reference box's bottom are dropped
  int occupancy_cap = 4;             ///< points counted per cell at most
  double blur_cells = 1.0;           ///< [cells] Gaussian sigma on both maps (0: none)
  double template_margin_m = 0.0;    ///< [m] the template box grows by this on each side (xy)
  int min_points = 50;               ///< template, search crop and the moved box need this many points
  double min_score = 0.2;            ///< weaker correlation peaks give the motion prior
  double prior_weight = 0.2;         ///< [1/m] correlation lost per metre away from the motion prior
  double stay_margin = 0.1;          ///< a peak must beat the motion prior's position by this much correlation, else that position is kept
  double static_margin = 0.0;        ///< a peak must beat standing still (the reference box) by this much, else the target stands still
  bool search_at_prior = true;       ///< centre the search crop at the motion prior's position (false: at the reference box, as P2P)
  double motion_damping = 1.0;       ///< share of the tracker's own last step the motion prior repeats
  bool yaw_search = false;           ///< rotate the template over yaw_steps angles in +-yaw_range_deg
  double yaw_range_deg = 10.0;       ///< [deg]
  int yaw_steps = 5;                 ///< angles tried (odd, so 0 is one of them)
  bool z_from_points = false;        ///< false: z kept from the reference box
  double first_template_weight = 0.5;  ///< share of the first frame's template in the score (0: previous frame only, as P2P)
  bool reuse_template = true;        ///< a template with too few points: use the last one that had enough
  int refine_min_points = 20;        ///< a moved box with this many points of frame t is re-centred on them (0: never)
  double refine_quantile = 0.05;     ///< the points' extent: their q and 1-q quantiles along each box axis
  double refine_max_shift_m = 0.5;   ///< [m] the re-centring's largest shift per axis
  double cue_share = 1.0;            ///< share of the frame's virtual cue points used, evenly strided (1: all, as LiDAR points; 0: none)
  int settle_frames = 3;             ///< the start gate (src/trackers/start_gate.hpp): frames held still before it applies (0: off)
  double start_max_m = 1.0;          ///< [m] the start gate's longest first step of a settled box
  P2PStyleRegions search_region;
};

const params::Schema<P2PStyleParams>& p2p_style_params_schema();

/// The matcher settings of one category (grid, feature, yaw offsets).
p2p::BevMatchConfig match_config(const P2PStyleParams& params, const P2PStyleRegion& region);

class P2PStyleTracker : public Tracker {
 public:
  explicit P2PStyleTracker(const P2PStyleParams& params);
  void init(const contracts::Frame& frame, const contracts::FirstBox& first) override;
  TrackOutput track(const contracts::Frame& frame, const Box& reference) override;

 private:
  P2PStyleParams params_;
  P2PStyleRegion region_;
  p2p::BevMatchConfig match_;
  int min_points_ = 50;  ///< the category's min_points (its region's, else the parameter's)
  /// The frame's points with cue_share of its cues (the frame's own points when that is all of them).
  const Eigen::Matrix3Xd& used_points(const contracts::Frame& frame);
  Eigen::Matrix3Xd used_points_;      ///< used_points()'s copy when cues are left out
  Eigen::Matrix3Xd previous_points_;  ///< frame t-1's points around its box, global frame
  Eigen::Matrix3Xf first_template_;   ///< frame 0's points inside the first box (ground dropped), its frame
  Eigen::Matrix3Xf last_template_;    ///< the last template with min_points, in its reference box's frame
  Box last_box_;                      ///< the tracker's box of frame t-1
  Eigen::Vector3d last_step_ = Eigen::Vector3d::Zero();  ///< its own last centre step (global)
  bool has_step_ = false;
  StartGate start_;                   ///< refuses a settled box's implausibly long first step

  void keep_points(const contracts::Frame& frame, const Box& box);
};

}  // namespace sot::trackers

#pragma once
// The input both learned models see, built the same way at training and at test time (no torch
// here): the previous and the current frame's points, expressed in the reference box's frame,
// cropped to the model's search region (PROTOCOL section 4) above the ground (the object, not the
// road), N points sampled from each with a seeded draw. One pair gives 2N rows of kPointChannels
// floats:
//     x, y, z [m, reference box frame], t (0 previous, 1 current), valid (1 a point, 0 padding),
//     mask (previous frame: 1 inside the reference box, 0 outside; current frame: 0.5, unknown,
//     as M2Track's targetness channel), cue (1 a virtual cue point, 0 a LiDAR point)
// rows 0..N-1 from the previous frame, N..2N-1 from the current one. A frame with fewer than N
// points in its crop repeats drawn points; a frame with none gives N padding rows (all zero).
// Besides the rows, a pair has a context of kContextChannels floats: the box size (w, l, h) and
// the category as one-hot over the seven tracking categories (one model for all of them).
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "src/contracts/frame.hpp"
#include "src/core/box.hpp"
#include "src/core/token.hpp"

namespace sot::trackers::learned {

inline constexpr int kPointChannels = 7;
inline constexpr int kCategories = 7;
inline constexpr int kContextChannels = 3 + kCategories;
/// [m] points less than this above the reference box's bottom are ground and are not cropped.
inline constexpr double kGroundClearance = 0.2;

/// The two learned models.
enum class ModelKind { p2p_lite, m2track_lite };
/// "p2p-lite" / "m2track-lite" (the registry names).
std::string model_name(ModelKind kind);
/// Parses the names above; throws InputError naming `file` and `where`.
ModelKind parse_model_kind(const std::string& text, const std::string& file, const std::string& where);

/// A crop in the reference box frame: lo < p < hi on every axis (strict, as P2P) [m].
struct SearchRegion {
  Eigen::Vector3d lo, hi;
};
/// P2P's regions (PROTOCOL section 4): Car [-4.8, 4.8]^2 x [-1.5, 1.5], Pedestrian
/// [-1.92, 1.92]^2 x [-1.5, 1.5], Truck / Trailer / Bus [-9.6, 9.6]^2 x [-3, 3]. Bicycle and
/// Motorcycle, which P2P gives no region on nuScenes, take the Car region (a bicycle moves up to
/// ~3 m between keyframes, beyond the pedestrian region). Unknown categories: the Car region.
SearchRegion p2p_search_region(const std::string& category);
/// M2Track's crop (PROTOCOL section 4): the reference box enlarged by 1.25 plus 2 m on each axis
/// of the box frame (Open3DSOT crops per axis): half extents l * 1.25 / 2 + 2 along x,
/// w * 1.25 / 2 + 2 along y, h * 1.25 / 2 + 2 along z.
SearchRegion m2track_search_region(const Eigen::Vector3d& wlh);
/// The model's region with its floor raised to kGroundClearance above the box's bottom (-h / 2):
/// what both models crop.
SearchRegion search_region(ModelKind kind, const std::string& category, const Eigen::Vector3d& wlh);

/// 0..6: Car, Pedestrian, Truck, Trailer, Bus, Bicycle, Motorcycle (the weights' input: fixed here, and the
/// taxonomy's order, which a test checks); -1 for any other name.
int category_index(const std::string& category);
/// The context of a pair: w, l, h, then the category's one-hot (all zero for an unknown one).
std::vector<float> pair_context(const std::string& category, const Eigen::Vector3d& wlh);

/// Points in a box frame, with whether each is a virtual cue.
struct LocalCloud {
  Eigen::Matrix3Xd xyz;
  std::vector<std::uint8_t> cue;  ///< per column: 1 a cue point
  Eigen::Index size() const { return xyz.cols(); }
};

/// The points of `xyz` (global, 3 x M) strictly inside `region` of `reference`'s frame, in that
/// frame; `source` (empty, or one per point) marks the cue points.
LocalCloud crop_to_box_frame(const Box& reference, const Eigen::Matrix3Xd& xyz, const std::vector<contracts::PointSource>& source,
                             const SearchRegion& region);

/// n indices into 0..available-1 drawn with splitmix64 from `seed`: without repetition when
/// available >= n (a partial Fisher-Yates shuffle), else every index once then draws with
/// repetition. Empty when available == 0.
std::vector<int> sample_indices(int available, int n, std::uint64_t seed);

/// The seed of a frame's draws: the model seed, the tracklet and the sample tokens (independent
/// of thread and call order).
std::uint64_t frame_seed(std::uint64_t seed, const Token& tracklet, const Token& sample, std::uint64_t salt = 0);

/// The reference box of size `wlh` in its own frame (centre 0, no turn): what the previous frame's
/// mask channel and the tracker's target evidence count points inside.
Box reference_box_in_own_frame(const Eigen::Vector3d& wlh);

/// Appends the N rows of one frame to `rows`: sampled points of `local` (reference box frame).
/// `previous` = the previous frame (t 0, mask 1 inside the box of size `wlh` at the origin, else
/// 0); otherwise the current frame (t 1, mask 0.5). Returns the indices of `local` used per row
/// (-1 for padding).
std::vector<int> append_frame_rows(std::vector<float>& rows, const LocalCloud& local, int n, bool previous, const Eigen::Vector3d& wlh,
                                   std::uint64_t seed);

/// What a model predicts, in the reference box frame, and how the tracker composes it: the
/// previous frame's object is at `recentre` (x, y; never gated: it pulls the box back onto the
/// object), the object moved from there by `motion` (x, y, yaw) when `moving`; for m2track-lite the
/// second stage adds `refine` (x, y, in the first-stage box's frame). z never changes (the box
/// stays on the ground it was given on).
struct ModelOutput {
  Eigen::Vector2d recentre = Eigen::Vector2d::Zero();
  Eigen::Vector3d motion = Eigen::Vector3d::Zero();
  bool moving = false;
  Eigen::Vector2d refine = Eigen::Vector2d::Zero();
};
/// The motion (dx, dy, dz = 0, dyaw) of the reference box that the output gives.
Eigen::Vector4d compose_motion(const ModelOutput& out);

/// The current box from a motion (dx, dy, dz, dyaw) in the reference box frame: the centre moves by
/// R_ref * d, the heading turns by dyaw about the box's z axis; the size is the reference's.
Box apply_motion(const Box& reference, const Eigen::Vector4d& motion);
/// The motion from `reference` to `target` in the reference box frame (inverse of apply_motion
/// for upright boxes): d = R_ref^T (c_target - c_ref), dyaw = wrap(yaw_target - yaw_ref).
Eigen::Vector4d motion_between(const Box& reference, const Box& target);

}  // namespace sot::trackers::learned

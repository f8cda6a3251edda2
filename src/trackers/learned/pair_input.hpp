#pragma once
// The input both learned models see, built the same way at training and at test time (no torch
// here): the previous and the current frame's points, expressed in the reference box's frame,
// cropped to the model's search region (PROTOCOL section 4), N points sampled from each with a
// seeded draw, and a time channel. One pair gives 2N rows of kPointChannels floats:
//     x, y, z [m, reference box frame], t (0 previous, 1 current), valid (1 a point, 0 padding)
// rows 0..N-1 from the previous frame, N..2N-1 from the current one. A frame with fewer than N
// points in its crop repeats drawn points; a frame with none gives N padding rows (all zero).
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "src/core/box.hpp"
#include "src/core/token.hpp"

namespace sot::trackers::learned {

inline constexpr int kPointChannels = 5;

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
/// M2Track's crop (PROTOCOL section 4): the reference box enlarged by 1.25 plus 2 m, as
/// Open3DSOT's axis-aligned crop in the box frame: half extent max(w, l, h) * 1.25 / 2 + 2 m.
SearchRegion m2track_search_region(const Eigen::Vector3d& wlh);
SearchRegion search_region(ModelKind kind, const std::string& category, const Eigen::Vector3d& wlh);

/// The points of `xyz` (global, 3 x M) strictly inside `region` of `reference`'s frame, in that frame.
Eigen::Matrix3Xd crop_to_box_frame(const Box& reference, const Eigen::Matrix3Xd& xyz, const SearchRegion& region);

/// n indices into 0..available-1 drawn with splitmix64 from `seed`: without repetition when
/// available >= n (a partial Fisher-Yates shuffle), else every index once then draws with
/// repetition. Empty when available == 0.
std::vector<int> sample_indices(int available, int n, std::uint64_t seed);

/// The seed of a frame's draws: the model seed, the tracklet and the sample tokens (independent
/// of thread and call order).
std::uint64_t frame_seed(std::uint64_t seed, const Token& tracklet, const Token& sample, std::uint64_t salt = 0);

/// Appends the N rows of one frame (time channel t) to `rows`: sampled points of `local` (3 x M,
/// reference box frame). Returns the indices of `local` used per row (-1 for padding).
std::vector<int> append_frame_rows(std::vector<float>& rows, const Eigen::Matrix3Xd& local, int n, float t, std::uint64_t seed);

/// The current box from a motion (dx, dy, dz, dyaw) in the reference box frame: the centre moves by
/// R_ref * d, the heading turns by dyaw about the box's z axis; the size is the reference's.
Box apply_motion(const Box& reference, const Eigen::Vector4d& motion);
/// The motion from `reference` to `target` in the reference box frame (inverse of apply_motion
/// for upright boxes): d = R_ref^T (c_target - c_ref), dyaw = wrap(yaw_target - yaw_ref).
Eigen::Vector4d motion_between(const Box& reference, const Box& target);

}  // namespace sot::trackers::learned

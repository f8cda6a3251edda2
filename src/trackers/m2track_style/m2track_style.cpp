#include "src/trackers/m2track_style/m2track_style.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "src/trackers/covering_shift.hpp"
#include "src/trackers/m2track_style/voxel_index.hpp"

namespace sot::trackers {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

/// Half extents of `box` scaled by `scale` plus `offset` on every side, in the box frame (x = length).
Eigen::Vector3d half_extent(const Box& box, double scale, double offset) {
  return {box.length() * scale / 2 + offset, box.width() * scale / 2 + offset, box.height() * scale / 2 + offset};
}

/// The points strictly inside the region around `box` (half extents `half` in the box frame), in
/// the box frame. A cheap distance test in the xy plane rejects most of the scan first.
Eigen::Matrix3Xd crop_local(const Eigen::Matrix3Xd& xyz, Eigen::Index begin, Eigen::Index end, const Box& box,
                            const Eigen::Vector3d& half) {
  const Eigen::Matrix3d Rt = box.orientation.toRotationMatrix().transpose();
  const Eigen::Vector3d c = box.center;
  const double reach = half.head<2>().norm();
  std::vector<Eigen::Vector3d> kept;
  kept.reserve(512);
  for (Eigen::Index i = begin; i < end; ++i) {
    const double dx = xyz(0, i) - c.x(), dy = xyz(1, i) - c.y();
    if (std::abs(dx) >= reach || std::abs(dy) >= reach) continue;
    const Eigen::Vector3d p = Rt * (xyz.col(i) - c);
    if (std::abs(p.x()) < half.x() && std::abs(p.y()) < half.y() && std::abs(p.z()) < half.z()) kept.push_back(p);
  }
  Eigen::Matrix3Xd out(3, static_cast<Eigen::Index>(kept.size()));
  for (std::size_t i = 0; i < kept.size(); ++i) out.col(static_cast<Eigen::Index>(i)) = kept[i];
  return out;
}

/// Columns of `local` (frame of a box of size `wlh` at the origin moved by `m`) inside that box
/// scaled by `scale` plus `offset`, above the ground (the box bottom + margin), expressed in the
/// moved box's frame.
Eigen::Matrix3Xd segment(const Eigen::Matrix3Xd& local, const Box& box, const m2track::Motion& m, double scale,
                         double offset, double ground_margin) {
  const Eigen::Vector3d half = half_extent(box, scale, offset);
  const double floor_z = -box.height() / 2 + ground_margin;
  const double c = std::cos(m.yaw), s = std::sin(m.yaw);
  std::vector<Eigen::Vector3d> kept;
  for (Eigen::Index i = 0; i < local.cols(); ++i) {
    const Eigen::Vector3d d = local.col(i) - m.t;
    const Eigen::Vector3d p(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
    if (std::abs(p.x()) <= half.x() && std::abs(p.y()) <= half.y() && std::abs(p.z()) <= half.z() && p.z() > floor_z)
      kept.push_back(p);
  }
  Eigen::Matrix3Xd out(3, static_cast<Eigen::Index>(kept.size()));
  for (std::size_t i = 0; i < kept.size(); ++i) out.col(static_cast<Eigen::Index>(i)) = kept[i];
  return out;
}

/// The columns of a and then b.
Eigen::Matrix3Xd concat(const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b) {
  Eigen::Matrix3Xd out(3, a.cols() + b.cols());
  out << a, b;
  return out;
}

/// The points above the box bottom + margin (box frame).
Eigen::Matrix3Xd above_ground(const Eigen::Matrix3Xd& local, const Box& box, double ground_margin) {
  const double floor_z = -box.height() / 2 + ground_margin;
  Eigen::Index n = 0;
  for (Eigen::Index i = 0; i < local.cols(); ++i) n += local(2, i) > floor_z ? 1 : 0;
  Eigen::Matrix3Xd out(3, n);
  n = 0;
  for (Eigen::Index i = 0; i < local.cols(); ++i)
    if (local(2, i) > floor_z) out.col(n++) = local.col(i);
  return out;
}

/// At most `n` columns, evenly strided (deterministic).
Eigen::Matrix3Xd stride(const Eigen::Matrix3Xd& pts, int n) {
  if (pts.cols() <= n) return pts;
  Eigen::Matrix3Xd out(3, n);
  for (int i = 0; i < n; ++i) out.col(i) = pts.col(static_cast<Eigen::Index>(i) * pts.cols() / n);
  return out;
}

/// The box moved by `m` expressed in the reference box's frame.
Box moved(const Box& reference, const m2track::Motion& m) {
  Box b = reference;
  b.center = reference.center + reference.orientation * m.t;
  b.orientation = (reference.orientation * yaw_quaternion(m.yaw)).normalized();
  return b;
}

}  // namespace

M2TrackStyleTracker::M2TrackStyleTracker(const M2TrackParams& params)
    : params_(params), registration_(params.registration()) {}

void M2TrackStyleTracker::init(const contracts::Frame& frame, const contracts::FirstBox& first) {
  previous_reference_.reset();
  template_.resize(3, 0);
  template_age_ = 0;
  state_ = M2TrackState::fallback;
  motion_ = {};
  start_ = StartGate{params_.settle_frames, params_.start_max_m};
  start_.start(first.box.center);
  remember(frame, first.box);
}

Eigen::Index M2TrackStyleTracker::raw_count(const contracts::Frame& frame) const {
  // The contract orders the raw points first, then the cues (Frame::points).
  const auto n = static_cast<Eigen::Index>(frame.points.size());
  return std::clamp<Eigen::Index>(n - static_cast<Eigen::Index>(frame.num_cues()), 0, n);
}

void M2TrackStyleTracker::remember(const contracts::Frame& frame, const Box& box) {
  const Eigen::Vector3d half = half_extent(box, params_.region_scale, params_.region_offset_m);
  const Eigen::Matrix3d R = box.orientation.toRotationMatrix();
  const Eigen::Index raw = raw_count(frame), all = static_cast<Eigen::Index>(frame.points.size());
  previous_raw_ = (R * crop_local(frame.points.xyz, 0, raw, box, half)).colwise() + box.center;
  previous_cues_ = (R * crop_local(frame.points.xyz, raw, all, box, half)).colwise() + box.center;
}

m2track::Motion M2TrackStyleTracker::motion_prior(const Box& reference) const {
  m2track::Motion m;
  if (!previous_reference_) return m;
  const Eigen::Vector3d v = reference.center - previous_reference_->center;
  m.t = params_.prior_damping * (reference.orientation.conjugate() * v);
  m.yaw = params_.prior_damping * wrap_angle(reference.yaw() - previous_reference_->yaw());
  if (!m.finite()) return {};
  return m;
}

TrackOutput M2TrackStyleTracker::track(const contracts::Frame& frame, const Box& reference) {
  const m2track::Motion prior = motion_prior(reference);
  previous_reference_ = reference;
  const Eigen::Vector3d region = half_extent(reference, params_.region_scale, params_.region_offset_m);

  // Both frames in the reference box's frame, cropped to the search region (PROTOCOL section 4);
  // raw points and virtual cues apart (cues: "sparse" uses the cues only where the raw target is
  // too sparse to register).
  const Eigen::Index raw = raw_count(frame), all = static_cast<Eigen::Index>(frame.points.size());
  const auto seg = [&](const Eigen::Matrix3Xd& local) {
    return segment(local, reference, {}, params_.segment_scale, params_.segment_offset_m, params_.ground_margin_m);
  };
  const Eigen::Matrix3Xd previous_raw = crop_local(previous_raw_, 0, previous_raw_.cols(), reference, region);
  const Eigen::Matrix3Xd current_raw = crop_local(frame.points.xyz, 0, raw, reference, region);
  // Target of frame t-1: inside the enlarged reference box, ground removed.
  Eigen::Matrix3Xd source = seg(previous_raw);
  Eigen::Matrix3Xd current_local = current_raw;
  const bool with_cues = params_.cues == "always" || (params_.cues == "sparse" && source.cols() < params_.min_points);
  if (with_cues && (previous_cues_.cols() > 0 || all > raw)) {
    source = concat(source, seg(crop_local(previous_cues_, 0, previous_cues_.cols(), reference, region)));
    current_local = concat(current_raw, crop_local(frame.points.xyz, raw, all, reference, region));
  }
  source = stride(source, params_.max_source_points);
  // Too few: the last segment that had enough (box-frame points), if recent.
  ++template_age_;
  if (source.cols() < params_.min_points && template_.cols() >= params_.min_points && template_age_ <= params_.template_frames)
    source = template_;
  // Candidates of frame t: the search region, ground removed.
  const Eigen::Matrix3Xd target = above_ground(current_local, reference, params_.ground_margin_m);

  source_points_ = static_cast<int>(source.cols());
  candidate_points_ = static_cast<int>(target.cols());
  TrackOutput out;
  m2track::Motion m = prior;
  state_ = M2TrackState::fallback;
  if (source.cols() >= params_.min_points && target.cols() >= params_.min_points) {
    // Cells of half the largest query radius: a query visits at most 5 x 5 x 5 cells.
    const m2track::VoxelIndex index(target, std::max(params_.max_distance_m, params_.coarse_step_m) / 2);
    const m2track::Motion start = m2track::coarse_start(source, index, prior, params_.coarse_search());
    const m2track::RegistrationResult fit = m2track::register_points(source, target, index, start, registration_);
    const double ratio = static_cast<double>(fit.inliers) / static_cast<double>(source.cols());
    if (fit.motion.finite() && ratio >= params_.min_inlier_ratio) {
      const m2track::RegistrationResult still = m2track::score_motion(source, index, {}, registration_);
      const bool small = fit.motion.t.head<2>().norm() < params_.static_motion_m &&
                         std::abs(fit.motion.yaw) < params_.static_yaw_deg * kDeg;
      const bool no_better = still.mean_cost <= fit.mean_cost + params_.static_cost_margin;
      if (small || no_better || fit.inliers < params_.min_moving_inliers) {
        state_ = M2TrackState::static_target;
        m = {};
        out.points_used = still.inliers;
      } else {
        state_ = M2TrackState::moving;
        m = fit.motion;
        out.points_used = fit.inliers;
      }
    }
  }
  if (!start_.allows(moved(reference, m).center)) {  // a settled box's implausible start: held still
    state_ = M2TrackState::fallback;
    m = {};
  }
  Box box = moved(reference, m);
  // The target's points in frame t, in the moved box's frame.
  const Eigen::Matrix3Xd own =
      segment(target, reference, m, params_.segment_scale, params_.segment_offset_m, params_.ground_margin_m);
  if (state_ != M2TrackState::fallback && own.cols() >= params_.min_points) {
    template_ = stride(own, params_.max_source_points);
    template_age_ = 0;
  }
  if (state_ == M2TrackState::moving && params_.refine) {
    // Refinement: the smallest xy shift of the moved box that covers its segmented points.
    if (own.cols() >= params_.min_points) {
      const Eigen::Vector2d shift = covering_shift_xy(own, reference.length() / 2, reference.width() / 2, params_.refine_quantile,
                                                      params_.refine_max_shift_m);
      const Eigen::Vector3d s(shift.x(), shift.y(), 0.0);
      if (s.allFinite()) box.center += box.orientation * s;
    }
  }
  if (!box.center.allFinite() || !box.orientation.coeffs().allFinite()) {
    box = reference;
    state_ = M2TrackState::fallback;
    m = {};
  }
  motion_ = m;
  start_.record(box.center);
  out.fallback = state_ == M2TrackState::fallback;
  out.box = box;
  remember(frame, box);
  return out;
}

}  // namespace sot::trackers

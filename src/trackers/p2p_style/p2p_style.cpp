#include "src/trackers/p2p_style/p2p_style.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "src/core/error_text.hpp"
#include "src/trackers/covering_shift.hpp"

namespace sot::trackers {

namespace {

// Points of `xyz` (global) strictly inside (-half, half) in the frame of `box` (centre and rotation
// only), in that frame. The bounding circle of the region's footprint is tested first.
Eigen::Matrix3Xf crop_in_box_frame(const Box& box, const Eigen::Matrix3Xd& xyz, const Eigen::Vector3d& half,
                                   double z_floor = -std::numeric_limits<double>::infinity()) {
  const Eigen::Matrix3d Rt = box.orientation.toRotationMatrix().transpose();
  const Eigen::Vector3d& c = box.center;
  const double r2 = half.x() * half.x() + half.y() * half.y();
  std::vector<Eigen::Vector3f> kept;
  kept.reserve(256);
  for (Eigen::Index k = 0; k < xyz.cols(); ++k) {
    const double dx = xyz(0, k) - c.x(), dy = xyz(1, k) - c.y();
    if (dx * dx + dy * dy >= r2) continue;
    const Eigen::Vector3d p = Rt * (xyz.col(k) - c);
    if (std::abs(p.x()) < half.x() && std::abs(p.y()) < half.y() && std::abs(p.z()) < half.z() && p.z() >= z_floor) kept.push_back(p.cast<float>());
  }
  Eigen::Matrix3Xf out(3, static_cast<Eigen::Index>(kept.size()));
  for (std::size_t k = 0; k < kept.size(); ++k) out.col(static_cast<Eigen::Index>(k)) = kept[k];
  return out;
}

// Columns of `local` (box frame) inside the rectangle |x| <= hx, |y| <= hy centred at `at`.
Eigen::Matrix3Xf inside_footprint(const Eigen::Matrix3Xf& local, const Eigen::Vector2d& at, double hx, double hy) {
  std::vector<Eigen::Index> idx;
  for (Eigen::Index k = 0; k < local.cols(); ++k)
    if (std::abs(local(0, k) - at.x()) <= hx && std::abs(local(1, k) - at.y()) <= hy) idx.push_back(k);
  Eigen::Matrix3Xf out(3, static_cast<Eigen::Index>(idx.size()));
  for (std::size_t k = 0; k < idx.size(); ++k) out.col(static_cast<Eigen::Index>(k)) = local.col(idx[k]);
  return out;
}

double median_z(const Eigen::Matrix3Xf& pts) {
  std::vector<float> z;
  z.reserve(static_cast<std::size_t>(pts.cols()));
  for (Eigen::Index k = 0; k < pts.cols(); ++k) z.push_back(pts(2, k));
  const auto mid = z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2);
  std::nth_element(z.begin(), mid, z.end());
  return static_cast<double>(*mid);
}

Eigen::Vector3d half_of(const P2PStyleRegion& r) { return {r.half_extent_m[0], r.half_extent_m[1], r.half_extent_m[2]}; }

p2p::BevFeature parse_feature(const std::string& name) {
  if (name == "occupancy") return p2p::BevFeature::occupancy;
  if (name == "height") return p2p::BevFeature::height;
  return p2p::BevFeature::both;
}

}  // namespace

const P2PStyleRegion* P2PStyleRegions::find(const std::string& category) const {
  if (category == "Car") return &car;
  if (category == "Pedestrian") return &pedestrian;
  if (category == "Truck") return &truck;
  if (category == "Trailer") return &trailer;
  if (category == "Bus") return &bus;
  if (category == "Bicycle") return &bicycle;
  if (category == "Motorcycle") return &motorcycle;
  return nullptr;
}

const params::Schema<P2PStyleParams>& p2p_style_params_schema() {
  using params::Check;
  using params::Range;
  static const params::Schema<P2PStyleParams> schema = [] {
    params::Schema<P2PStyleRegion> region;
    region.field("half_extent_m", &P2PStyleRegion::half_extent_m, "m",
                 "crop (-x, x) x (-y, y) x (-z, z) in the reference box frame (x along its length)",
                 Check::count(3, Range::between(0.1, 100)))
        .field("cell_m", &P2PStyleRegion::cell_m, "m", "bird's-eye cell size", Range::between(0.01, 5))
        .field("min_points", &P2PStyleRegion::min_points, "", "this category's min_points (0: the tracker's min_points)",
               Range::between(0, 100000))
        .rule([](const P2PStyleRegion& r, const params::Value& v) {
          if (r.cell_m * 4 > std::min(r.half_extent_m[0], r.half_extent_m[1]))
            v.fail_at("cell_m", "must be at most a quarter of the region's smaller horizontal half extent");
          if (std::max(r.half_extent_m[0], r.half_extent_m[1]) / r.cell_m > 1000)
            v.fail_at("cell_m", "gives more than 2000 cells across the region");
        });
    params::Schema<P2PStyleRegions> regions;
    regions.block("Car", &P2PStyleRegions::car, region)
        .block("Pedestrian", &P2PStyleRegions::pedestrian, region)
        .block("Truck", &P2PStyleRegions::truck, region)
        .block("Trailer", &P2PStyleRegions::trailer, region)
        .block("Bus", &P2PStyleRegions::bus, region)
        .block("Bicycle", &P2PStyleRegions::bicycle, region)
        .block("Motorcycle", &P2PStyleRegions::motorcycle, region);
    params::Schema<P2PStyleParams> s;
    s.field("feature", &P2PStyleParams::feature, "", "what a bird's-eye cell holds: occupancy, height, or both as two channels",
            Check::one_of({"occupancy", "height", "both"}))
        .field("score", &P2PStyleParams::score, "", "how a template window is scored (cv::matchTemplate's TM_CCORR_NORMED or TM_CCOEFF_NORMED)",
               Check::one_of({"ccorr_normed", "ccoeff_normed"}))
        .field("ground_clearance_m", &P2PStyleParams::ground_clearance_m, "m",
               "points lower than this above the reference box's bottom face (the ground) are dropped from both frames",
               Range::between(-10, 10))
        .field("occupancy_cap", &P2PStyleParams::occupancy_cap, "", "points counted per cell at most", Range::between(1, 1000))
        .field("blur_cells", &P2PStyleParams::blur_cells, "cells", "Gaussian sigma applied to both maps (0: none)",
               Range::between(0, 10))
        .field("template_margin_m", &P2PStyleParams::template_margin_m, "m",
               "the template box (the reference box in the previous frame) grows by this on each side", Range::between(0, 5))
        .field("min_points", &P2PStyleParams::min_points, "", "template, search crop and the moved box need this many points (else the motion prior)",
               Range::between(1, 100000))
        .field("min_score", &P2PStyleParams::min_score, "", "a correlation peak below this gives the motion prior",
               Range::between(-1, 1))
        .field("prior_weight", &P2PStyleParams::prior_weight, "1/m",
               "correlation lost per metre between a candidate and the motion prior's position", Range::between(0, 10))
        .field("stay_margin", &P2PStyleParams::stay_margin, "",
               "a correlation peak must beat the score at the motion prior's position by this, else that position is kept",
               Range::between(0, 2))
        .field("static_margin", &P2PStyleParams::static_margin, "",
               "a correlation peak must beat the score of standing still (the reference box's position) by this, else the target "
               "stands still (checked before stay_margin; 0: no static decision)",
               Range::between(0, 2))
        .field("search_at_prior", &P2PStyleParams::search_at_prior, "",
               "centre the search crop at the motion prior's position (false: at the reference box, as P2P)")
        .field("motion_damping", &P2PStyleParams::motion_damping, "",
               "share of the tracker's own last step repeated by the motion prior (0: standing still)", Range::between(0, 1))
        .field("yaw_search", &P2PStyleParams::yaw_search, "",
               "rotate the template over yaw_steps angles (off: the yaw is kept, as P2P on nuScenes)")
        .field("yaw_range_deg", &P2PStyleParams::yaw_range_deg, "deg", "yaw search: angles in [-range, range]",
               Range::between(0, 90))
        .field("yaw_steps", &P2PStyleParams::yaw_steps, "", "yaw search: angles tried (odd, so that 0 is one)",
               Range::between(1, 61))
        .field("z_from_points", &P2PStyleParams::z_from_points, "",
               "z moved by the median height of the matched points minus the template's (false: z kept)")
        .field("first_template_weight", &P2PStyleParams::first_template_weight, "",
               "weight of the first frame's template (its points inside the first box) beside the previous frame's; 0: the previous frame's only, as P2P",
               Range::between(0, 1))
        .field("reuse_template", &P2PStyleParams::reuse_template, "",
               "when the previous frame's template has too few points, correlate the last one that had enough")
        .field("cue_share", &P2PStyleParams::cue_share, "",
               "share of the frame's virtual cue points the tracker uses, evenly strided in their order (1: every cue "
               "counts like a LiDAR point; 0: cues ignored, the boxes of a run without cues)",
               Range::between(0, 1))
        .field("refine_min_points", &P2PStyleParams::refine_min_points, "",
               "a box that moved (by the match or the motion prior) with at least this many points of frame t inside it "
               "(footprint x 1.1 + 0.1 m, ground dropped) is shifted the least that covers them (0: never)",
               Range::between(0, 100000))
        .field("refine_quantile", &P2PStyleParams::refine_quantile, "",
               "the points' extent for the re-centring: their q and 1-q quantiles along each box axis", Range::between(0, 0.5))
        .field("refine_max_shift_m", &P2PStyleParams::refine_max_shift_m, "m", "the re-centring's largest shift per axis",
               Range::between(0, 10));
    start_gate_fields(s, &P2PStyleParams::settle_frames, &P2PStyleParams::start_max_m)
        .block("search_region", &P2PStyleParams::search_region, regions)
        .rule([](const P2PStyleParams& p, const params::Value& v) {
          if (p.yaw_steps % 2 == 0) v.fail_at("yaw_steps", "must be odd, so that 0 is one of the angles");
        });
    return s;
  }();
  return schema;
}

p2p::BevMatchConfig match_config(const P2PStyleParams& params, const P2PStyleRegion& region) {
  p2p::BevMatchConfig m;
  m.cell_m = region.cell_m;
  m.feature = parse_feature(params.feature);
  m.score = params.score == "ccoeff_normed" ? p2p::BevScore::ccoeff_normed : p2p::BevScore::ccorr_normed;
  m.occupancy_cap = params.occupancy_cap;
  m.blur_cells = params.blur_cells;
  m.prior_weight = params.prior_weight;
  m.stay_margin = params.stay_margin;
  m.static_margin = params.static_margin;
  m.yaw_offsets = {0.0};
  if (params.yaw_search && params.yaw_steps > 1) {
    m.yaw_offsets.clear();
    const double range = params.yaw_range_deg * std::numbers::pi / 180.0;
    const int half = params.yaw_steps / 2;
    for (int i = -half; i <= half; ++i) m.yaw_offsets.push_back(range * i / half);
  }
  return m;
}

P2PStyleTracker::P2PStyleTracker(const P2PStyleParams& params) : params_(params) {}

void P2PStyleTracker::init(const contracts::Frame& frame, const contracts::FirstBox& first) {
  const P2PStyleRegion* region = params_.search_region.find(first.category);
  if (!region) throw TrackerError("p2p-style has no search region for category " + quote_for_error(first.category));
  region_ = *region;
  min_points_ = region_.min_points > 0 ? region_.min_points : params_.min_points;
  match_ = match_config(params_, region_);
  last_box_ = first.box;
  last_step_.setZero();
  has_step_ = false;
  start_ = StartGate{params_.settle_frames, params_.start_max_m};
  start_.start(first.box.center);
  last_template_.resize(3, 0);
  keep_points(frame, first.box);
  const Eigen::Matrix3Xf local = crop_in_box_frame(first.box, previous_points_, half_of(region_),
                                                   -first.box.height() / 2 + params_.ground_clearance_m);
  first_template_ = inside_footprint(local, Eigen::Vector2d::Zero(), first.box.length() / 2 + params_.template_margin_m,
                                     first.box.width() / 2 + params_.template_margin_m);
}

const Eigen::Matrix3Xd& P2PStyleTracker::used_points(const contracts::Frame& frame) {
  // The contract orders a frame's raw points first, then its cues (contracts::Frame::points).
  const auto all = static_cast<Eigen::Index>(frame.points.size());
  const auto cues = static_cast<Eigen::Index>(frame.num_cues());
  if (cues == 0 || params_.cue_share >= 1.0) return frame.points.xyz;
  const Eigen::Index raw = all - cues;
  // Cue j is kept when floor((j + 1) s) > floor(j s): floor(cues x s) of them (the terms
  // telescope), evenly spread.
  const double s = params_.cue_share;
  const auto kept = static_cast<Eigen::Index>(std::floor(static_cast<double>(cues) * s));
  used_points_.resize(3, raw + kept);
  used_points_.leftCols(raw) = frame.points.xyz.leftCols(raw);
  Eigen::Index k = raw;
  for (Eigen::Index j = 0; j < cues; ++j)
    if (std::floor(static_cast<double>(j + 1) * s) > std::floor(static_cast<double>(j) * s))
      used_points_.col(k++) = frame.points.xyz.col(raw + j);
  return used_points_;
}

void P2PStyleTracker::keep_points(const contracts::Frame& frame, const Box& box) {
  // The next call's template is the part of this crop inside its reference box (this box, or the
  // ground truth in previous-GT mode): the search region around this box holds it.
  const Eigen::Matrix3Xf local = crop_in_box_frame(box, used_points(frame), half_of(region_));
  previous_points_ = (box.pose() * local.cast<double>());
}

TrackOutput P2PStyleTracker::track(const contracts::Frame& frame, const Box& reference) {
  const Eigen::Vector3d half = half_of(region_);
  const Eigen::Matrix3d R = reference.orientation.toRotationMatrix();
  // Motion prior: the tracker's own last step, damped, from the reference box (standing still first).
  const Eigen::Vector3d prior_step = has_step_ ? Eigen::Vector3d(params_.motion_damping * last_step_) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d prior_local = R.transpose() * prior_step;

  // 1. Both frames in the reference box's frame, cropped to the search region.
  // Ground dropped: points lower than the clearance above the reference box's bottom face.
  const double z_floor = -reference.height() / 2 + params_.ground_clearance_m;
  // The search crop is centred at the motion prior's position (search_at_prior) or at the
  // reference box (P2P); its points are relative to that centre, in the reference box's axes.
  const Eigen::Vector2d centre = params_.search_at_prior ? Eigen::Vector2d(prior_local.head<2>()) : Eigen::Vector2d::Zero();
  Box search_box = reference;
  search_box.center = reference.center + R * Eigen::Vector3d(centre.x(), centre.y(), 0.0);
  const Eigen::Matrix3Xf search = crop_in_box_frame(search_box, used_points(frame), half, z_floor);
  const Eigen::Matrix3Xf previous = crop_in_box_frame(reference, previous_points_, half, z_floor);
  // 2. The template: the previous frame's points inside the (enlarged) reference box.
  const double tx = reference.length() / 2 + params_.template_margin_m, ty = reference.width() / 2 + params_.template_margin_m;
  Eigen::Matrix3Xf templ = inside_footprint(previous, Eigen::Vector2d::Zero(), tx, ty);
  if (templ.cols() >= min_points_) {
    last_template_ = templ;
  } else if (params_.reuse_template) {
    templ = last_template_;
  }

  TrackOutput out;
  out.fallback = true;
  Eigen::Vector3d local_step = prior_local;
  double yaw = 0.0;
  if (templ.cols() >= min_points_ && search.cols() >= min_points_) {
    // 3. Correlation of the template (and the first frame's) over the search map.
    const p2p::SearchExtent extent{half.x(), half.y(), -half.z(), half.z()};
    const double w_first = first_template_.cols() >= min_points_ ? params_.first_template_weight : 0.0;
    const Eigen::Vector2d standing = -centre;  // the reference box's own position in the search map
    const p2p::BevMatch m = p2p::match_bev({{&templ, 1.0 - w_first}, {&first_template_, w_first}}, Eigen::Vector2d(tx, ty),
                                           search, extent, match_, prior_local.head<2>() - centre, &standing);
    // The peak counts only where the moved box holds min_points points of frame t too: on a
    // fading target (occluded, leaving the field of view) a template of many points still finds
    // a peak, over a few stray points, and the motion prior would then repeat that jump.
    const Eigen::Matrix3Xf matched =
        m.found ? inside_footprint(search, m.offset, reference.length() / 2, reference.width() / 2) : Eigen::Matrix3Xf(3, 0);
    if (m.found && m.score >= params_.min_score && matched.cols() >= min_points_) {
      local_step = Eigen::Vector3d(centre.x() + m.offset.x(), centre.y() + m.offset.y(), 0.0);
      yaw = m.yaw;
      // 4. Height from the points: the matched points' median height minus the template's.
      if (params_.z_from_points) local_step.z() = median_z(matched) - median_z(templ);
      out.fallback = false;
      out.points_used = static_cast<int>(matched.cols());
    }
  }
  // 5. Re-centring of a box that moved: onto frame t's points inside it (search crop coordinates
  // are relative to `centre`; the points are taken relative to the moved box).
  if (params_.refine_min_points > 0 && local_step.head<2>().squaredNorm() > 0) {
    const Eigen::Vector2d at = local_step.head<2>() - centre;
    const Eigen::Matrix3Xf own = inside_footprint(search, at, reference.length() / 2 * 1.1 + 0.1, reference.width() / 2 * 1.1 + 0.1);
    if (own.cols() >= params_.refine_min_points) {
      const Eigen::Matrix2Xd xy = own.topRows<2>().cast<double>().colwise() - at;
      const Eigen::Vector2d shift = covering_shift_xy(xy, reference.length() / 2, reference.width() / 2, params_.refine_quantile,
                                                      params_.refine_max_shift_m);
      if (shift.allFinite()) local_step.head<2>() += shift;
    }
  }
  if (!start_.allows(reference.center + R * local_step)) {  // a settled box's implausible start: held still
    local_step.setZero();
    yaw = 0.0;
    out.fallback = true;
  }
  out.box = reference;
  out.box.center = reference.center + R * local_step;
  if (yaw != 0.0) out.box.orientation = (reference.orientation * yaw_quaternion(yaw)).normalized();
  if (!out.box.center.allFinite()) out.box.center = reference.center;  // never NaN (a corrupt input)
  start_.record(out.box.center);

  last_step_ = out.box.center - last_box_.center;
  has_step_ = true;
  last_box_ = out.box;
  keep_points(frame, out.box);
  return out;
}

}  // namespace sot::trackers

#include "src/cues/association_quality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sot::cues {

CueFitResult fit_cue(const Box& own, const Eigen::Vector3d& camera_global, const Eigen::Vector3d& cue_global, double factor) {
  CueFitResult r;
  if (own.contains(cue_global, factor)) {
    r.fit = CueFit::inside;
    return r;
  }
  // The ray o + t d (t = distance from the camera) against the enlarged box, in the box frame
  // (x along the length, y the width, z the height), slab by slab.
  const Eigen::Vector3d o = own.to_local(camera_global), c = own.to_local(cue_global);
  const double range = (c - o).norm();
  r.fit = CueFit::off;
  if (!(range > 0)) return r;
  const Eigen::Vector3d d = (c - o) / range;
  const Eigen::Vector3d half(0.5 * own.length() * factor, 0.5 * own.width() * factor, 0.5 * own.height() * factor);
  double t_in = -std::numeric_limits<double>::infinity(), t_out = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (std::abs(o[a]) > half[a]) return r;
      continue;
    }
    double t0 = (-half[a] - o[a]) / d[a], t1 = (half[a] - o[a]) / d[a];
    if (t0 > t1) std::swap(t0, t1);
    t_in = std::max(t_in, t0);
    t_out = std::min(t_out, t1);
  }
  if (t_in > t_out || t_out < 0) return r;
  if (range > t_out) {
    r.fit = CueFit::behind;
    r.depth_error_m = range - t_out;
  } else {
    r.fit = CueFit::in_front;
    r.depth_error_m = std::max(0.0, std::max(t_in, 0.0) - range);
  }
  return r;
}

CueFits fit_cues(const contracts::Frame& frame, const contracts::Keyframe& keyframe, const CueSet& set, double factor) {
  std::map<std::string, const Box*> by_token;
  for (const contracts::AnnotatedBox& b : keyframe.boxes) by_token[b.token.str()] = &b.box;
  // The mask summaries are camera by camera in file order: index them by (camera, mask).
  std::map<std::pair<int, int>, const Box*> own_box;
  for (const MaskSummary& m : set.masks) {
    const auto it = by_token.find(m.annotation);
    own_box[{m.camera, m.mask}] = m.annotation.empty() || it == by_token.end() ? nullptr : it->second;
  }
  CueFits out;
  out.own.reserve(set.cues.size());
  out.in_any_box.reserve(set.cues.size());
  for (const Cue& c : set.cues) {
    const auto it = own_box.find({c.camera, c.mask});
    const Box* own = it == own_box.end() ? nullptr : it->second;
    if (own == nullptr) {
      out.own.push_back({});
    } else {
      const Eigen::Vector3d camera = frame.cameras[static_cast<std::size_t>(c.camera)].camera2global().translation();
      out.own.push_back(fit_cue(*own, camera, c.global_xyz, factor));
    }
    bool any = false;
    for (const contracts::AnnotatedBox& b : keyframe.boxes)
      if (b.box.contains(c.global_xyz, factor)) {
        any = true;
        break;
      }
    out.in_any_box.push_back(any);
  }
  return out;
}

void AssociationQuality::add(const CueFits& fits) {
  cues += fits.own.size();
  for (const char a : fits.in_any_box) in_any_box += a != 0;
  for (const CueFitResult& f : fits.own) {
    ++by_fit[static_cast<std::size_t>(f.fit)];
    if (f.fit == CueFit::behind) behind_m.push_back(f.depth_error_m);
    if (f.fit == CueFit::in_front) in_front_m.push_back(f.depth_error_m);
  }
}

void AssociationQuality::merge(const AssociationQuality& other) {
  cues += other.cues;
  in_any_box += other.in_any_box;
  for (std::size_t i = 0; i < by_fit.size(); ++i) by_fit[i] += other.by_fit[i];
  behind_m.insert(behind_m.end(), other.behind_m.begin(), other.behind_m.end());
  in_front_m.insert(in_front_m.end(), other.in_front_m.begin(), other.in_front_m.end());
}

double median_of(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>((values.size() - 1) / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

std::string own_box_problem(const masks::MaskSource& source) {
  if (source.kind != masks::MaskSource::Kind::coco && source.kind != masks::MaskSource::Kind::png) return "";
  return source.name() + " masks name no annotation, so no cue has an own box to be measured against (use files or oracle masks)";
}

}  // namespace sot::cues

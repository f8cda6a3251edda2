#include "src/trackers/learned/pair_input.hpp"

#include <cmath>
#include <numeric>

#include <Eigen/Geometry>

#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/splitmix.hpp"
#include "src/core/transform.hpp"

namespace sot::trackers::learned {

std::string model_name(ModelKind kind) { return kind == ModelKind::p2p_lite ? "p2p-lite" : "m2track-lite"; }

ModelKind parse_model_kind(const std::string& text, const std::string& file, const std::string& where) {
  if (text == "p2p-lite") return ModelKind::p2p_lite;
  if (text == "m2track-lite") return ModelKind::m2track_lite;
  throw InputError(file, where, "expected p2p-lite or m2track-lite, got " + quote_for_error(text));
}

SearchRegion p2p_search_region(const std::string& category) {
  const auto region = [](double xy, double z) { return SearchRegion{{-xy, -xy, -z}, {xy, xy, z}}; };
  if (category == "Pedestrian") return region(1.92, 1.5);
  if (category == "Truck" || category == "Trailer" || category == "Bus") return region(9.6, 3.0);
  return region(4.8, 1.5);
}

SearchRegion m2track_search_region(const Eigen::Vector3d& wlh) {
  // Box frame axes: x along the length, y along the width, z up.
  const Eigen::Vector3d half(wlh.y() * 1.25 / 2.0 + 2.0, wlh.x() * 1.25 / 2.0 + 2.0, wlh.z() * 1.25 / 2.0 + 2.0);
  return {-half, half};
}

SearchRegion search_region(ModelKind kind, const std::string& category, const Eigen::Vector3d& wlh) {
  SearchRegion r = kind == ModelKind::p2p_lite ? p2p_search_region(category) : m2track_search_region(wlh);
  r.lo.z() = std::max(r.lo.z(), -wlh.z() / 2.0 + kGroundClearance);
  return r;
}

int category_index(const std::string& category) {
  static const char* const names[kCategories] = {"Car", "Pedestrian", "Truck", "Trailer", "Bus", "Bicycle", "Motorcycle"};
  for (int i = 0; i < kCategories; ++i)
    if (category == names[i]) return i;
  return -1;
}

std::vector<float> pair_context(const std::string& category, const Eigen::Vector3d& wlh) {
  std::vector<float> c(kContextChannels, 0.0f);
  for (int k = 0; k < 3; ++k) c[static_cast<std::size_t>(k)] = static_cast<float>(wlh[k]);
  if (const int i = category_index(category); i >= 0) c[static_cast<std::size_t>(3 + i)] = 1.0f;
  return c;
}

LocalCloud crop_to_box_frame(const Box& reference, const Eigen::Matrix3Xd& xyz, const std::vector<contracts::PointSource>& source,
                             const SearchRegion& region) {
  const Eigen::Matrix3d rt = reference.orientation.toRotationMatrix().transpose();
  const bool marked = source.size() == static_cast<std::size_t>(xyz.cols());
  LocalCloud out;
  out.xyz.resize(3, xyz.cols());
  Eigen::Index kept = 0;
  for (Eigen::Index i = 0; i < xyz.cols(); ++i) {
    const Eigen::Vector3d p = rt * (xyz.col(i) - reference.center);
    if ((p.array() > region.lo.array()).all() && (p.array() < region.hi.array()).all()) {
      out.xyz.col(kept++) = p;
      out.cue.push_back(marked && source[static_cast<std::size_t>(i)] == contracts::PointSource::cue ? 1 : 0);
    }
  }
  out.xyz.conservativeResize(3, kept);
  return out;
}

std::vector<int> sample_indices(int available, int n, std::uint64_t seed) {
  std::vector<int> out;
  if (available <= 0 || n <= 0) return out;
  std::uint64_t state = seed;
  const auto draw = [&state](std::uint64_t bound) {
    state = splitmix64(state);
    return state % bound;  // bias < bound / 2^64: negligible
  };
  std::vector<int> all(static_cast<std::size_t>(available));
  std::iota(all.begin(), all.end(), 0);
  const int take = std::min(available, n);
  for (int i = 0; i < take; ++i) {  // partial Fisher-Yates
    const auto j = static_cast<std::size_t>(i) + draw(static_cast<std::uint64_t>(available - i));
    std::swap(all[static_cast<std::size_t>(i)], all[j]);
  }
  out.assign(all.begin(), all.begin() + take);
  while (static_cast<int>(out.size()) < n) out.push_back(static_cast<int>(draw(static_cast<std::uint64_t>(available))));
  return out;
}

std::uint64_t frame_seed(std::uint64_t seed, const Token& tracklet, const Token& sample, std::uint64_t salt) {
  std::uint64_t x = splitmix64(seed ^ 0x6c6561726e6564ull);  // "learned"
  for (const std::uint64_t v : {tracklet.hi, tracklet.lo, sample.hi, sample.lo, salt}) x = splitmix64(x ^ v);
  return x;
}

Box reference_box_in_own_frame(const Eigen::Vector3d& wlh) {
  Box b;
  b.center.setZero();
  b.orientation.setIdentity();
  b.wlh = wlh;
  return b;
}

std::vector<int> append_frame_rows(std::vector<float>& rows, const LocalCloud& local, int n, bool previous, const Eigen::Vector3d& wlh,
                                   std::uint64_t seed) {
  std::vector<int> used = sample_indices(static_cast<int>(local.size()), n, seed);
  if (used.empty()) {
    rows.insert(rows.end(), static_cast<std::size_t>(n) * kPointChannels, 0.0f);
    return std::vector<int>(static_cast<std::size_t>(n), -1);
  }
  const Box box = reference_box_in_own_frame(wlh);
  for (const int i : used) {
    const auto p = local.xyz.col(i);
    const float mask = previous ? (box.contains(p) ? 1.0f : 0.0f) : 0.5f;
    rows.insert(rows.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()), previous ? 0.0f : 1.0f,
                             1.0f, mask, static_cast<float>(local.cue[static_cast<std::size_t>(i)])});
  }
  return used;
}

Eigen::Vector4d compose_motion(const ModelOutput& out) {
  Eigen::Vector2d centre = out.recentre;
  double yaw = 0.0;
  if (out.moving) {
    centre += out.motion.head<2>();
    yaw = out.motion.z();
  }
  const double c = std::cos(yaw), s = std::sin(yaw);
  centre += Eigen::Vector2d(c * out.refine.x() - s * out.refine.y(), s * out.refine.x() + c * out.refine.y());
  return {centre.x(), centre.y(), 0.0, yaw};
}

Box apply_motion(const Box& reference, const Eigen::Vector4d& motion) {
  Box out = reference;
  out.center = reference.center + reference.orientation * motion.head<3>();
  out.orientation = (reference.orientation * Eigen::Quaterniond(Eigen::AngleAxisd(motion[3], Eigen::Vector3d::UnitZ()))).normalized();
  return out;
}

Eigen::Vector4d motion_between(const Box& reference, const Box& target) {
  Eigen::Vector4d m;
  m.head<3>() = reference.to_local(target.center);
  m[3] = wrap_angle(target.yaw() - reference.yaw());
  return m;
}

}  // namespace sot::trackers::learned

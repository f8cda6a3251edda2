#include "eval/drift.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "src/core/transform.hpp"

namespace sot::eval {

bool is_static_tracklet(const GtTracklet& tracklet, double threshold_m) {
  if (tracklet.frames.empty()) return true;
  const Eigen::Vector3d& c0 = tracklet.frames.front().box.center;
  for (const GtFrame& f : tracklet.frames) {
    if ((f.box.center - c0).head<2>().norm() >= threshold_m) return false;
  }
  return true;
}

namespace {

double median(std::vector<double>& v) {
  if (v.empty()) return 0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double hi = v[mid];
  if (v.size() % 2 == 1) return hi;
  const double lo = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lo + hi);
}

struct Errors {
  std::vector<double> center, yaw;
  void add(double c, double y) {
    center.push_back(c);
    yaw.push_back(y);
  }
  DriftCell cell() {
    DriftCell d;
    d.frames = static_cast<long>(center.size());
    if (center.empty()) return d;
    double cs = 0, ys = 0;
    for (std::size_t i = 0; i < center.size(); ++i) {
      cs += center[i];
      ys += yaw[i];
    }
    d.center_mean_m = cs / static_cast<double>(center.size());
    d.yaw_mean_deg = ys / static_cast<double>(yaw.size());
    d.center_median_m = median(center);
    d.yaw_median_deg = median(yaw);
    return d;
  }
};

}  // namespace

DriftRun drift_of_run(const GroundTruthIndex& gt, const std::vector<const contracts::TrackRecord*>& slot,
                      const std::vector<bool>& covered, const std::vector<char>& tracklet_static, int max_frame,
                      ErrorMode mode) {
  std::vector<Errors> by_frame[2];
  by_frame[0].resize(static_cast<std::size_t>(max_frame) + 1);
  by_frame[1].resize(static_cast<std::size_t>(max_frame) + 1);
  Errors all[2];
  double along_sum = 0, yaw_signed_sum = 0;
  long static_frames = 0;
  constexpr double kDeg = 180.0 / std::numbers::pi;
  for (std::size_t f = 0; f < gt.num_frames(); ++f) {
    const int k = gt.frame_in_tracklet(f);
    if (k == 0 || slot[f] == nullptr || !covered[static_cast<std::size_t>(gt.category_of(f))]) continue;
    const Box& g = gt.frame(f).box;
    const Box& p = slot[f]->box;
    const int m = tracklet_static[static_cast<std::size_t>(gt.tracklet_of(f))] ? kStatic : kMoving;
    const double center = center_error(g, p, mode);
    const double yaw_signed = wrap_angle(p.yaw() - g.yaw()) * kDeg;
    by_frame[m][static_cast<std::size_t>(k)].add(center, std::abs(yaw_signed));
    all[m].add(center, std::abs(yaw_signed));
    if (m == kStatic) {
      const double heading = g.yaw();
      const Eigen::Vector2d d = (p.center - g.center).head<2>();
      along_sum += d.x() * std::cos(heading) + d.y() * std::sin(heading);
      yaw_signed_sum += yaw_signed;
      ++static_frames;
    }
  }
  DriftRun out;
  for (int m = 0; m < 2; ++m) {
    for (Errors& e : by_frame[m]) out.by_frame[m].push_back(e.cell());
    out.all[m] = all[m].cell();
  }
  if (static_frames > 0) {
    out.static_along_heading_mean_m = along_sum / static_cast<double>(static_frames);
    out.static_yaw_signed_mean_deg = yaw_signed_sum / static_cast<double>(static_frames);
  }
  return out;
}

std::vector<int> drift_table_frames(int max_frame) {
  std::vector<int> out;
  for (int k : {1, 2, 3, 5, 10, 15, 20, 25, 30, 35, 40, 50, 60, 80, 100})
    if (k <= max_frame) out.push_back(k);
  if (out.empty() || out.back() != max_frame) {
    if (max_frame >= 1 && max_frame <= 100) out.push_back(max_frame);
  }
  return out;
}

}  // namespace sot::eval

#include "src/cues/point_stats.hpp"

#include <algorithm>
#include <stdexcept>

#include "src/core/box.hpp"

namespace sot::cues {

std::vector<BoxPoints> count_box_points(const contracts::Keyframe& keyframe, const Eigen::Matrix3Xd& raw_global,
                                        const Eigen::Matrix3Xd& cues_global) {
  std::vector<BoxPoints> out;
  out.reserve(keyframe.boxes.size());
  for (const contracts::AnnotatedBox& b : keyframe.boxes) {
    BoxPoints p;
    p.raw = count_points_in_box(b.box, raw_global);
    p.with_cues = p.raw + (cues_global.cols() > 0 ? count_points_in_box(b.box, cues_global) : 0);
    out.push_back(p);
  }
  return out;
}

int coarse_bin(int points) { return points < 50 ? 0 : points <= 300 ? 1 : 2; }

int fine_bin(int points) {
  const auto it = std::upper_bound(kFineBinLower.begin(), kFineBinLower.end(), points);
  return std::max(0, static_cast<int>(it - kFineBinLower.begin()) - 1);
}

std::string fine_bin_name(std::size_t bin) {
  if (bin >= kFineBinLower.size()) throw std::out_of_range("fine_bin_name: no bin " + std::to_string(bin));
  const int lo = kFineBinLower[bin];
  if (bin + 1 == kFineBinLower.size()) return std::to_string(lo) + "+";
  const int hi = kFineBinLower[bin + 1] - 1;
  return lo == hi ? std::to_string(lo) : std::to_string(lo) + "-" + std::to_string(hi);
}

void PointHistogram::add(const BoxPoints& p) {
  ++annotations;
  ++raw[static_cast<std::size_t>(coarse_bin(p.raw))];
  ++with_cues[static_cast<std::size_t>(coarse_bin(p.with_cues))];
  ++raw_fine[static_cast<std::size_t>(fine_bin(p.raw))];
  ++with_cues_fine[static_cast<std::size_t>(fine_bin(p.with_cues))];
}

std::string category_of(const contracts::AnnotatedBox& box) { return box.tracking_category.empty() ? "(other)" : box.tracking_category; }

std::map<std::string, PointHistogram> histograms_by_category(const std::vector<contracts::Keyframe>& keyframes,
                                                             const std::vector<std::vector<BoxPoints>>& counts) {
  if (counts.size() != keyframes.size()) throw std::invalid_argument("histograms_by_category: one count list per keyframe expected");
  std::map<std::string, PointHistogram> out;
  for (std::size_t i = 0; i < keyframes.size(); ++i) {
    if (counts[i].size() != keyframes[i].boxes.size()) throw std::invalid_argument("histograms_by_category: one count per box expected");
    for (std::size_t b = 0; b < counts[i].size(); ++b) out[category_of(keyframes[i].boxes[b])].add(counts[i][b]);
  }
  return out;
}

}  // namespace sot::cues

#include "datasets/synth/realism.hpp"

#include <algorithm>
#include <cmath>

namespace sot::synth {

void ScanStatistics::add(const PointCloud& scan, int rings) {
  ++scans;
  std::vector<int> per_ring(static_cast<std::size_t>(rings), 0);
  for (Eigen::Index i = 0; i < scan.size(); ++i) {
    const double x = scan.xyz(0, i), y = scan.xyz(1, i), z = scan.xyz(2, i);
    const double h = std::hypot(x, y);
    if (std::sqrt(h * h + z * z) < 1.0) ++near_1m;
    if (h > 50.0) ++beyond_50m;
    const auto bin = std::min<std::size_t>(horizontal_range_hist.size() - 1, static_cast<std::size_t>(h * 10.0));
    ++horizontal_range_hist[bin];
    intensity_sum += scan.intensity.empty() ? 0.0 : scan.intensity[i];
    if (!scan.ring.empty()) {
      const int r = static_cast<int>(scan.ring[i]);
      if (r >= 0 && r < rings) ++per_ring[r];
    }
  }
  points += scan.size();
  for (int n : per_ring) min_points_per_ring = std::min(min_points_per_ring, n), max_points_per_ring = std::max(max_points_per_ring, n);
}

void ScanStatistics::merge(const ScanStatistics& o) {
  scans += o.scans, points += o.points, near_1m += o.near_1m, beyond_50m += o.beyond_50m;
  intensity_sum += o.intensity_sum;
  min_points_per_ring = std::min(min_points_per_ring, o.min_points_per_ring);
  max_points_per_ring = std::max(max_points_per_ring, o.max_points_per_ring);
  for (std::size_t i = 0; i < horizontal_range_hist.size(); ++i) horizontal_range_hist[i] += o.horizontal_range_hist[i];
}

double ScanStatistics::horizontal_range_quantile(double q) const {
  const double target = q * static_cast<double>(points);
  long acc = 0;
  for (std::size_t i = 0; i < horizontal_range_hist.size(); ++i) {
    acc += horizontal_range_hist[i];
    if (static_cast<double>(acc) >= target) return 0.1 * (static_cast<double>(i) + 0.5);
  }
  return 0.1 * static_cast<double>(horizontal_range_hist.size());
}

void AnnotationStatistics::merge(const AnnotationStatistics& o) {
  for (const auto& [k, v] : o.per_category) per_category[k] += v;
  car += o.car, car_below_50 += o.car_below_50, car_above_300 += o.car_above_300, car_zero += o.car_zero;
  samples += o.samples;
}

void MaskSetStatistics::merge(const MaskSetStatistics& o) {
  files += o.files, masks += o.masks, bytes += o.bytes, render_ms += o.render_ms, segment_ms += o.segment_ms;
  for (const auto& [label, n] : o.masks_per_label) masks_per_label[label] += n;
}

void StageTimes::merge(const StageTimes& o) {
  world_ms += o.world_ms, scan_ms += o.scan_ms, count_ms += o.count_ms, render_ms += o.render_ms;
  segment_ms += o.segment_ms, jpeg_ms += o.jpeg_ms, write_ms += o.write_ms, keyframes += o.keyframes;
}

}  // namespace sot::synth

#pragma once
// Realism figures of a generated dataset, measured while it is generated: the LiDAR scan statistics
// that PROTOCOL section 1 gives for the real scan, and the sparsity of car annotations of paper
// Fig. 1 (nuScenes: 81% of car annotations have < 50 points, 7% > 300).
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/core/point_cloud.hpp"

namespace sot::synth {

struct ScanStatistics {
  long scans = 0, points = 0, near_1m = 0, beyond_50m = 0;
  double intensity_sum = 0.0;
  int min_points_per_ring = 1 << 30, max_points_per_ring = 0;  ///< over every scan and ring
  std::vector<long> horizontal_range_hist = std::vector<long>(1500, 0);  ///< 0.1 m bins of horizontal range, last bin open

  void add(const PointCloud& sensor_frame_scan, int rings);
  void merge(const ScanStatistics& o);
  double near_share() const { return points ? double(near_1m) / double(points) : 0.0; }
  double beyond_50m_share() const { return points ? double(beyond_50m) / double(points) : 0.0; }
  double mean_intensity() const { return points ? intensity_sum / double(points) : 0.0; }
  /// Quantile of the horizontal range [m] (bin resolution 0.1 m).
  double horizontal_range_quantile(double q) const;
};

struct AnnotationStatistics {
  std::map<std::string, long> per_category;  ///< annotations per nuScenes category
  long car = 0, car_below_50 = 0, car_above_300 = 0, car_zero = 0;
  long samples = 0;
  void merge(const AnnotationStatistics& o);
  double car_below_50_share() const { return car ? double(car_below_50) / double(car) : 0.0; }
  double car_above_300_share() const { return car ? double(car_above_300) / double(car) : 0.0; }
};

/// One mask set written: the simulated segmentor's run on every camera image at one size (the
/// cameras' own: masks/; a smaller one: masks@WxH/). What it holds and what it cost.
struct MaskSetStatistics {
  long files = 0, masks = 0;
  std::uintmax_t bytes = 0;                    ///< sizes of its files on disk, summed
  std::map<std::string, long> masks_per_label;  ///< masks per nuImages class
  double render_ms = 0, segment_ms = 0;  ///< its own masks-only render (0 for the cameras' size: that render is shared) and segmentor [ms]
  void merge(const MaskSetStatistics& o);
};

/// Wall-clock time spent per stage, summed over threads [ms].
struct StageTimes {
  double world_ms = 0, scan_ms = 0, count_ms = 0, render_ms = 0, segment_ms = 0, jpeg_ms = 0, write_ms = 0;
  long keyframes = 0;
  void merge(const StageTimes& o);
};

}  // namespace sot::synth

#pragma once
// Nearest projected LiDAR points of one mask in pixel space: a uniform grid over the points'
// pixels, searched ring by ring. Ties in distance go to the lower point index, so the answer is
// exactly that of a plain loop (brute_force_nearest, the test oracle).
#include <cstdint>
#include <vector>

namespace sot::cues {

struct PixelPoint {
  int px = 0, py = 0;
};

class PixelIndex {
 public:
  explicit PixelIndex(std::vector<PixelPoint> points);
  std::size_t size() const { return points_.size(); }
  /// Indices of the min(k, size()) points nearest to (qx, qy), by squared distance then index.
  void nearest(int qx, int qy, int k, std::vector<int>& out) const;

 private:
  std::vector<PixelPoint> points_;
  int x0_ = 0, y0_ = 0, cell_ = 1, nx_ = 1, ny_ = 1;
  std::vector<int> cell_start_;  ///< nx * ny + 1 offsets into order_
  std::vector<int> order_;       ///< point indices grouped by cell, ascending inside a cell
};

/// The same answer by looking at every point.
std::vector<int> brute_force_nearest(const std::vector<PixelPoint>& points, int qx, int qy, int k);

}  // namespace sot::cues

#include "src/cues/pixel_index.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace sot::cues {
namespace {

std::int64_t dist2(const PixelPoint& p, int qx, int qy) {
  const std::int64_t dx = p.px - qx, dy = p.py - qy;
  return dx * dx + dy * dy;
}

// Keeps the k best (distance, index) pairs, sorted.
void offer(std::vector<std::pair<std::int64_t, int>>& best, std::size_t k, std::int64_t d, int i) {
  const std::pair<std::int64_t, int> c{d, i};
  if (best.size() == k && !(c < best.back())) return;
  best.insert(std::upper_bound(best.begin(), best.end(), c), c);
  if (best.size() > k) best.pop_back();
}

}  // namespace

PixelIndex::PixelIndex(std::vector<PixelPoint> points) : points_(std::move(points)) {
  if (points_.empty()) return;
  int x1 = points_[0].px, y1 = points_[0].py;
  x0_ = x1;
  y0_ = y1;
  for (const auto& p : points_) {
    x0_ = std::min(x0_, p.px);
    y0_ = std::min(y0_, p.py);
    x1 = std::max(x1, p.px);
    y1 = std::max(y1, p.py);
  }
  // About two points per cell over the points' bounding box.
  const double area = static_cast<double>(x1 - x0_ + 1) * static_cast<double>(y1 - y0_ + 1);
  cell_ = std::max(1, static_cast<int>(std::ceil(std::sqrt(2.0 * area / static_cast<double>(points_.size())))));
  nx_ = (x1 - x0_) / cell_ + 1;
  ny_ = (y1 - y0_) / cell_ + 1;
  cell_start_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) + 1, 0);
  std::vector<int> cell_of(points_.size());
  for (std::size_t i = 0; i < points_.size(); ++i) {
    cell_of[i] = ((points_[i].py - y0_) / cell_) * nx_ + (points_[i].px - x0_) / cell_;
    ++cell_start_[static_cast<std::size_t>(cell_of[i]) + 1];
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  order_.resize(points_.size());
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < points_.size(); ++i) order_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[i])]++)] = static_cast<int>(i);
}

void PixelIndex::nearest(int qx, int qy, int k, std::vector<int>& out) const {
  out.clear();
  if (points_.empty() || k <= 0) return;
  const std::size_t want = std::min(static_cast<std::size_t>(k), points_.size());
  thread_local std::vector<std::pair<std::int64_t, int>> best;  // reused: no allocation per query
  best.clear();
  // Cell of the query, unclamped (floor division).
  const auto cell_coord = [this](int v, int origin) {
    const int d = v - origin;
    return d >= 0 ? d / cell_ : -((-d + cell_ - 1) / cell_);
  };
  const int cx = cell_coord(qx, x0_), cy = cell_coord(qy, y0_);
  const int max_ring = std::max({cx, nx_ - 1 - cx, cy, ny_ - 1 - cy, 0});
  const auto visit = [&](int gx, int gy) {
    if (gx < 0 || gx >= nx_ || gy < 0 || gy >= ny_) return;
    const std::size_t c = static_cast<std::size_t>(gy) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(gx);
    for (int j = cell_start_[c]; j < cell_start_[c + 1]; ++j) {
      const int i = order_[static_cast<std::size_t>(j)];
      offer(best, want, dist2(points_[static_cast<std::size_t>(i)], qx, qy), i);
    }
  };
  for (int r = 0; r <= max_ring; ++r) {
    for (int gy = cy - r; gy <= cy + r; ++gy) {
      if (gy < 0 || gy >= ny_) continue;
      if (gy == cy - r || gy == cy + r) {
        for (int gx = std::max(cx - r, 0); gx <= std::min(cx + r, nx_ - 1); ++gx) visit(gx, gy);
      } else {
        visit(cx - r, gy);
        if (r > 0) visit(cx + r, gy);
      }
    }
    // Points in rings beyond r are farther than r cells: more than r * cell_ pixels away.
    const std::int64_t bound = static_cast<std::int64_t>(r) * cell_;
    if (best.size() == want && best.back().first <= bound * bound) break;
  }
  for (const auto& b : best) out.push_back(b.second);
}

std::vector<int> brute_force_nearest(const std::vector<PixelPoint>& points, int qx, int qy, int k) {
  std::vector<std::pair<std::int64_t, int>> all;
  for (std::size_t i = 0; i < points.size(); ++i) all.emplace_back(dist2(points[i], qx, qy), static_cast<int>(i));
  std::sort(all.begin(), all.end());
  std::vector<int> out;
  for (std::size_t i = 0; i < all.size() && i < static_cast<std::size_t>(std::max(k, 0)); ++i) out.push_back(all[i].second);
  return out;
}

}  // namespace sot::cues

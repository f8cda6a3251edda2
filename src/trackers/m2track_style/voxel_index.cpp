#include "src/trackers/m2track_style/voxel_index.hpp"

#include <algorithm>
#include <cmath>

namespace sot::trackers::m2track {

namespace {
constexpr double kMaxCells = 2.0e6;

int clamp_cell(double v, int n) {
  if (!(v >= 0)) return 0;  // also NaN
  return v >= n - 1 ? n - 1 : static_cast<int>(v);
}
}  // namespace

VoxelIndex::VoxelIndex(const Eigen::Matrix3Xd& points, double cell) : cell_(cell) {
  const Eigen::Index n = points.cols();
  if (n == 0) return;
  origin_ = points.rowwise().minCoeff();
  const Eigen::Vector3d extent = points.rowwise().maxCoeff() - origin_;
  const auto count = [&](double c) { return (std::floor(extent.x() / c) + 1) * (std::floor(extent.y() / c) + 1) * (std::floor(extent.z() / c) + 1); };
  while (count(cell_) > kMaxCells) cell_ *= 2;
  inv_ = 1.0 / cell_;
  nx_ = static_cast<int>(std::floor(extent.x() * inv_)) + 1;
  ny_ = static_cast<int>(std::floor(extent.y() * inv_)) + 1;
  nz_ = static_cast<int>(std::floor(extent.z() * inv_)) + 1;
  const std::size_t cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) * static_cast<std::size_t>(nz_);
  std::vector<int> of(static_cast<std::size_t>(n));
  start_.assign(cells + 1, 0);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d p = (points.col(i) - origin_) * inv_;
    const int x = clamp_cell(p.x(), nx_), y = clamp_cell(p.y(), ny_), z = clamp_cell(p.z(), nz_);
    const int c = (z * ny_ + y) * nx_ + x;
    of[static_cast<std::size_t>(i)] = c;
    ++start_[static_cast<std::size_t>(c) + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  sorted_.resize(3, n);
  original_.resize(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {  // input order within a cell: ties resolve to the lower index
    const int s = fill[static_cast<std::size_t>(of[static_cast<std::size_t>(i)])]++;
    sorted_.col(s) = points.col(i);
    original_[static_cast<std::size_t>(s)] = static_cast<int>(i);
  }
}

Neighbour VoxelIndex::nearest(const Eigen::Vector3d& q, double radius) const {
  Neighbour best;
  if (original_.empty() || !q.allFinite() || !(radius >= 0)) return best;
  double best_d2 = radius * radius;
  const Eigen::Vector3d p = (q - origin_) * inv_;
  // The query's cell, possibly outside the grid.
  const double fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const double reach = radius * inv_ + 1;  // rings beyond this hold nothing within the radius
  if (fx < -reach || fy < -reach || fz < -reach || fx > nx_ + reach || fy > ny_ + reach || fz > nz_ + reach) return best;
  const int cx = static_cast<int>(fx), cy = static_cast<int>(fy), cz = static_cast<int>(fz);
  const int rings = static_cast<int>(std::ceil(radius * inv_));
  // Where the query sits inside its cell, per axis, in cell units (0..1).
  const double ox = p.x() - fx, oy = p.y() - fy, oz = p.z() - fz;
  // Squared distance [cells^2] from the query to the cells at offset d along one axis.
  const auto gap = [](int d, double o) {
    const double g = d < 0 ? o + (-d - 1) : (d > 0 ? (1 - o) + (d - 1) : 0.0);
    return g * g;
  };
  const double cell2 = cell_ * cell_;
  const auto scan = [&](int dx, int dy, int dz) {
    const int x = cx + dx, y = cy + dy, z = cz + dz;
    if (x < 0 || y < 0 || z < 0 || x >= nx_ || y >= ny_ || z >= nz_) return;
    if ((gap(dx, ox) + gap(dy, oy) + gap(dz, oz)) * cell2 > best_d2) return;  // the cell cannot hold a closer point
    const std::size_t c = static_cast<std::size_t>((z * ny_ + y) * nx_ + x);
    for (int s = start_[c]; s < start_[c + 1]; ++s) {
      const double d2 = (sorted_.col(s) - q).squaredNorm();
      const int idx = original_[static_cast<std::size_t>(s)];
      if (d2 < best_d2 || (d2 == best_d2 && (best.index < 0 || idx < best.index))) {
        best_d2 = d2;
        best.index = idx;
        best.squared_distance = d2;
      }
    }
  };
  for (int k = 0; k <= rings; ++k) {
    // A point in ring k is at least (k - 1) cells away from the query.
    if (k >= 2) {
      const double bound = (k - 1) * cell_;
      if (bound * bound > best_d2) break;
    }
    for (int dz = -k; dz <= k; ++dz) {
      for (int dy = -k; dy <= k; ++dy) {
        if (std::abs(dz) == k || std::abs(dy) == k) {
          for (int dx = -k; dx <= k; ++dx) scan(dx, dy, dz);
        } else {
          scan(-k, dy, dz);
          if (k > 0) scan(k, dy, dz);
        }
      }
    }
  }
  return best;
}

Neighbour brute_force_nearest(const Eigen::Matrix3Xd& points, const Eigen::Vector3d& q, double radius) {
  Neighbour best;
  double best_d2 = radius * radius;
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const double d2 = (points.col(i) - q).squaredNorm();
    if (d2 < best_d2 || (d2 == best_d2 && best.index < 0)) {
      best_d2 = d2;
      best.index = static_cast<int>(i);
      best.squared_distance = d2;
    }
  }
  return best;
}

}  // namespace sot::trackers::m2track

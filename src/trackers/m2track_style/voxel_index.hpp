#pragma once
// Nearest-neighbour queries on the points of one search region (a few thousand at most): a dense
// voxel grid over their bounding box, cells stored contiguously (CSR), searched in rings of cells
// around the query's cell until no closer point can remain. Exact (tested against
// brute_force_nearest) and deterministic: ties go to the lower index.
#include <vector>

#include <Eigen/Core>

namespace sot::trackers::m2track {

struct Neighbour {
  int index = -1;          ///< into the indexed points; -1: none within the radius
  double squared_distance = 0;
};

class VoxelIndex {
 public:
  /// Indexes `points` (3 x N, finite) with cubic cells of edge `cell` [m] (> 0); the cell grows
  /// when the bounding box would need more than ~2 million cells.
  VoxelIndex(const Eigen::Matrix3Xd& points, double cell);
  /// The nearest indexed point at distance <= radius, lowest index among ties.
  Neighbour nearest(const Eigen::Vector3d& q, double radius) const;
  int size() const { return static_cast<int>(original_.size()); }

 private:
  double cell_ = 1, inv_ = 1;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<int> start_;           ///< per cell (x fastest) + 1: begin of its points in sorted_
  Eigen::Matrix3Xd sorted_;          ///< points in cell order
  std::vector<int> original_;        ///< sorted_ column -> index into the input
};

/// The plain loop VoxelIndex must agree with.
Neighbour brute_force_nearest(const Eigen::Matrix3Xd& points, const Eigen::Vector3d& q, double radius);

}  // namespace sot::trackers::m2track

#include "datasets/synth/box_fit.hpp"

#include <algorithm>
#include <limits>

namespace sot::synth {

BoxFit box_fit(const Box& box, const Eigen::Matrix3Xd& xyz) {
  BoxFit fit;
  const Eigen::Vector3d half(0.5 * box.length(), 0.5 * box.width(), 0.5 * box.height());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (Eigen::Index i = 0; i < xyz.cols(); ++i) {
    const Eigen::Vector3d q = box.to_local(xyz.col(i));
    if (!(q.cwiseAbs().array() <= half.array()).all()) continue;
    ++fit.points;
    lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  }
  if (fit.points == 0) return fit;
  fit.length_gap = std::min(half.x() - hi.x(), half.x() + lo.x());
  fit.width_gap = std::min(half.y() - hi.y(), half.y() + lo.y());
  fit.top_gap = half.z() - hi.z();
  fit.bottom_gap = half.z() + lo.z();
  return fit;
}

void ScalingSensitivity::add(const Box& box, const Eigen::Matrix3Xd& xyz) {
  inside += count_points_in_box(box, xyz);
  inside_shrunk += count_points_in_box(box, xyz, 0.999);
  inside_grown += count_points_in_box(box, xyz, 1.001);
}

}  // namespace sot::synth

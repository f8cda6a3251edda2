#include "src/core/box.hpp"

#include <cmath>

namespace sot {

Box Box::from_yaw(const Eigen::Vector3d& center, const Eigen::Vector3d& wlh, double yaw) {
  Box b;
  b.center = center;
  b.wlh = wlh;
  b.orientation = yaw_quaternion(yaw);
  return b;
}

Box Box::transformed(const Transform& T) const {
  Box b = *this;
  b.center = T * center;
  b.orientation = Eigen::Quaterniond(T.linear() * orientation.toRotationMatrix()).normalized();
  return b;
}

Eigen::Vector3d Box::to_local(const Eigen::Vector3d& p) const { return orientation.conjugate() * (p - center); }

bool Box::contains(const Eigen::Vector3d& p, double wlh_factor) const {
  const Eigen::Vector3d q = to_local(p);
  return std::abs(q.x()) <= 0.5 * length() * wlh_factor && std::abs(q.y()) <= 0.5 * width() * wlh_factor &&
         std::abs(q.z()) <= 0.5 * height() * wlh_factor;
}

std::array<Eigen::Vector3d, 8> Box::corners() const {
  const double l = 0.5 * length(), w = 0.5 * width(), h = 0.5 * height();
  const double xs[4] = {l, l, -l, -l};
  const double ys[4] = {w, -w, -w, w};
  std::array<Eigen::Vector3d, 8> out;
  const Eigen::Matrix3d R = orientation.toRotationMatrix();
  for (int i = 0; i < 4; ++i) {
    out[i] = center + R * Eigen::Vector3d(xs[i], ys[i], h);
    out[4 + i] = center + R * Eigen::Vector3d(xs[i], ys[i], -h);
  }
  return out;
}

std::array<Eigen::Vector2d, 4> Box::bev_footprint() const {
  const double l = 0.5 * length(), w = 0.5 * width();
  const double c = std::cos(yaw()), s = std::sin(yaw());
  const double xs[4] = {l, -l, -l, l};
  const double ys[4] = {w, w, -w, -w};
  std::array<Eigen::Vector2d, 4> out;
  for (int i = 0; i < 4; ++i) {
    out[i] = Eigen::Vector2d(center.x() + c * xs[i] - s * ys[i], center.y() + s * xs[i] + c * ys[i]);
  }
  return out;
}

bool Box::is_valid() const {
  if (!center.allFinite() || !wlh.allFinite() || !orientation.coeffs().allFinite()) return false;
  if ((wlh.array() <= 0.0).any()) return false;
  return std::abs(orientation.norm() - 1.0) < 1e-6;
}

namespace {
// Shared inner loop: box-frame coordinates of every point, tested against half extents.
template <typename Visit>
void for_each_local(const Box& box, const Eigen::Matrix3Xd& xyz, Visit&& visit) {
  const Eigen::Matrix3d Rt = box.orientation.conjugate().toRotationMatrix();
  for (Eigen::Index i = 0; i < xyz.cols(); ++i) visit(static_cast<int>(i), Eigen::Vector3d(Rt * (xyz.col(i) - box.center)));
}
}  // namespace

int count_points_in_box(const Box& box, const Eigen::Matrix3Xd& xyz, double wlh_factor) {
  const Eigen::Vector3d half(0.5 * box.length() * wlh_factor, 0.5 * box.width() * wlh_factor, 0.5 * box.height() * wlh_factor);
  int n = 0;
  for_each_local(box, xyz, [&](int, const Eigen::Vector3d& q) { n += (q.cwiseAbs().array() <= half.array()).all(); });
  return n;
}

std::vector<bool> points_in_box(const Box& box, const Eigen::Matrix3Xd& xyz, double wlh_factor) {
  const Eigen::Vector3d half(0.5 * box.length() * wlh_factor, 0.5 * box.width() * wlh_factor, 0.5 * box.height() * wlh_factor);
  std::vector<bool> mask(static_cast<std::size_t>(xyz.cols()));
  for_each_local(box, xyz, [&](int i, const Eigen::Vector3d& q) { mask[i] = (q.cwiseAbs().array() <= half.array()).all(); });
  return mask;
}

std::vector<int> crop_indices_in_box_frame(const Box& box, const Eigen::Matrix3Xd& xyz, const Eigen::Vector3d& lo,
                                           const Eigen::Vector3d& hi) {
  std::vector<int> idx;
  for_each_local(box, xyz, [&](int i, const Eigen::Vector3d& q) {
    if ((q.array() > lo.array()).all() && (q.array() < hi.array()).all()) idx.push_back(i);
  });
  return idx;
}

std::vector<int> crop_indices_axis_aligned(const Eigen::Vector3d& center, const Eigen::Vector3d& half,
                                           const Eigen::Matrix3Xd& xyz) {
  std::vector<int> idx;
  const Eigen::Array3d lo = (center - half).array(), hi = (center + half).array();
  for (Eigen::Index i = 0; i < xyz.cols(); ++i) {
    const Eigen::Array3d p = xyz.col(i).array();
    if ((p > lo).all() && (p < hi).all()) idx.push_back(static_cast<int>(i));
  }
  return idx;
}

}  // namespace sot

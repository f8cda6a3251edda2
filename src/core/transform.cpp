#include "src/core/transform.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace sot {

Eigen::Quaterniond quaternion_wxyz(const std::array<double, 4>& q) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!std::isfinite(n) || std::abs(n - 1.0) > 1e-3) {
    throw std::invalid_argument("rotation quaternion has norm " + std::to_string(n) + ", expected 1");
  }
  return Eigen::Quaterniond(q[0] / n, q[1] / n, q[2] / n, q[3] / n);
}

Eigen::Quaterniond box_rotation_wxyz(const std::array<double, 4>& q) {
  const Eigen::Quaterniond normalised = quaternion_wxyz(q);  // validates
  const Eigen::Quaterniond raw(q[0], q[1], q[2], q[3]);
  return std::abs(raw.norm() - 1.0) <= 1e-12 ? raw : normalised;
}

std::array<double, 4> to_wxyz(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }

Transform make_transform(const std::array<double, 3>& translation, const std::array<double, 4>& rotation_wxyz) {
  return make_transform(Eigen::Vector3d(translation[0], translation[1], translation[2]), quaternion_wxyz(rotation_wxyz));
}

Transform make_transform(const Eigen::Vector3d& translation, const Eigen::Quaterniond& rotation) {
  Transform t = Transform::Identity();
  t.linear() = rotation.normalized().toRotationMatrix();
  t.translation() = translation;
  return t;
}

Transform from_matrix(const Eigen::Matrix4d& m) {
  Transform t = Transform::Identity();
  t.matrix() = m;
  return t;
}

Eigen::Quaterniond yaw_quaternion(double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
}

double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * M_PI);  // [-pi, pi]
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

double yaw_of(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return wrap_angle(std::atan2(x.y(), x.x()));
}

}  // namespace sot

#include "src/contracts/camera_model.hpp"

#include <Eigen/LU>

namespace sot::contracts {

CameraModel CameraModel::of(const Frame& frame, const CameraView& camera, int width, int height) {
  CameraModel m;
  // Eq. 1: lidar -> ego (lidar time) -> global -> ego (camera time) -> camera.
  m.lidar2cam = camera.sensor2ego.inverse() * camera.ego2global.inverse() * frame.ego2global * frame.lidar2ego;
  m.width = width > 0 ? width : camera.width;
  m.height = height > 0 ? height : camera.height;
  m.intrinsic = camera.intrinsic;
  if (camera.width > 0 && camera.height > 0) {
    m.intrinsic.row(0) *= static_cast<double>(m.width) / camera.width;
    m.intrinsic.row(1) *= static_cast<double>(m.height) / camera.height;
  }
  return m;
}

Eigen::Vector3d CameraModel::project(const Eigen::Vector3d& lidar_xyz) const {
  const Eigen::Vector3d p = lidar2cam * lidar_xyz;
  const Eigen::Vector3d uvw = intrinsic * p;  // Eq. 2
  return {uvw.x() / uvw.z(), uvw.y() / uvw.z(), p.z()};
}

Eigen::Vector3d CameraModel::lift(double u, double v, double depth) const {
  // Eq. 3-4: inverse intrinsics at the given depth; Eq. 5-6: the inverse chain back to the lidar.
  return Lifter(*this)(u, v, depth);
}

CameraModel::Lifter::Lifter(const CameraModel& camera)
    : intrinsic_inverse(camera.intrinsic.inverse()), cam2lidar(camera.lidar2cam.inverse()) {}

Eigen::Vector3d CameraModel::Lifter::operator()(double u, double v, double depth) const {
  return cam2lidar * (depth * (intrinsic_inverse * Eigen::Vector3d(u, v, 1.0)));
}

}  // namespace sot::contracts

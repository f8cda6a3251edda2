#include "src/cues/projection.hpp"

#include <cmath>

namespace sot::cues {

CameraModel CameraModel::of(const contracts::Frame& frame, const contracts::CameraView& camera, int width,
                            int height) {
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
  const Eigen::Vector3d cam = depth * (intrinsic.inverse() * Eigen::Vector3d(u, v, 1.0));
  return lidar2cam.inverse() * cam;
}

std::vector<ProjectedPoint> project_points(const Eigen::Matrix3Xd& lidar_xyz, const CameraModel& camera,
                                           const ProjectionOptions& options) {
  std::vector<ProjectedPoint> out;
  const Eigen::Matrix3d R = camera.lidar2cam.linear();
  const Eigen::Vector3d t = camera.lidar2cam.translation();
  const Eigen::Matrix3d& K = camera.intrinsic;
  const double lo = options.margin_px;
  const double hi_u = camera.width - options.margin_px, hi_v = camera.height - options.margin_px;
  for (Eigen::Index i = 0; i < lidar_xyz.cols(); ++i) {
    const Eigen::Vector3d p = R * lidar_xyz.col(i) + t;
    if (!(p.z() > options.min_depth_m)) continue;
    const Eigen::Vector3d uvw = K * p;
    const double u = uvw.x() / uvw.z(), v = uvw.y() / uvw.z();
    if (!(u >= lo && u < hi_u && v >= lo && v < hi_v)) continue;
    out.push_back({static_cast<int>(i), static_cast<int>(std::floor(u)), static_cast<int>(std::floor(v)),
                   static_cast<float>(p.z())});
  }
  return out;
}

}  // namespace sot::cues

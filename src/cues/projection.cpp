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
  return Lifter(*this)(u, v, depth);
}

CameraModel::Lifter::Lifter(const CameraModel& camera)
    : intrinsic_inverse(camera.intrinsic.inverse()), cam2lidar(camera.lidar2cam.inverse()) {}

Eigen::Vector3d CameraModel::Lifter::operator()(double u, double v, double depth) const {
  return cam2lidar * (depth * (intrinsic_inverse * Eigen::Vector3d(u, v, 1.0)));
}

std::vector<ProjectedPoint> project_points(const Eigen::Matrix3Xd& lidar_xyz, const CameraModel& camera,
                                           const ProjectionOptions& options) {
  std::vector<ProjectedPoint> out;
  out.reserve(static_cast<std::size_t>(lidar_xyz.cols()) / 4);
  // One 3x4 matrix K [R | t] for the pixels and the camera z row for the depth.
  const Eigen::Matrix3d R = camera.lidar2cam.linear();
  const Eigen::Vector3d t = camera.lidar2cam.translation();
  const Eigen::Matrix3d KR = camera.intrinsic * R;
  const Eigen::Vector3d Kt = camera.intrinsic * t;
  const Eigen::RowVector3d rz = R.row(2);
  const double tz = t.z();
  const double lo = options.margin_px;
  const double hi_u = camera.width - options.margin_px, hi_v = camera.height - options.margin_px;
  for (Eigen::Index i = 0; i < lidar_xyz.cols(); ++i) {
    const auto x = lidar_xyz.col(i);
    const double depth = rz.dot(x) + tz;
    if (!(depth > options.min_depth_m)) continue;
    const Eigen::Vector3d uvw = KR * x + Kt;
    const double u = uvw.x() / uvw.z(), v = uvw.y() / uvw.z();
    if (!(u >= lo && u < hi_u && v >= lo && v < hi_v)) continue;
    out.push_back({static_cast<int>(i), static_cast<int>(std::floor(u)), static_cast<int>(std::floor(v)),
                   static_cast<float>(depth)});
  }
  return out;
}

}  // namespace sot::cues

#include "src/cues/projection.hpp"

#include <cmath>

namespace sot::cues {

std::vector<ProjectedPoint> project_points(const Eigen::Matrix3Xd& lidar_xyz, const contracts::CameraModel& camera,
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

#pragma once
// Boxes with the nuScenes devkit conventions: size = [w, l, h]; the length lies along the box's
// local x (heading), the width along y, the height along z; the centre is the geometric centre.
#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "src/core/transform.hpp"

namespace sot {

struct Box {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< geometric centre [m]
  Eigen::Vector3d wlh = Eigen::Vector3d::Ones();      ///< width, length, height [m]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< unit quaternion, box -> frame

  static Box from_yaw(const Eigen::Vector3d& center, const Eigen::Vector3d& wlh, double yaw);

  double width() const { return wlh.x(); }
  double length() const { return wlh.y(); }
  double height() const { return wlh.z(); }
  /// Heading about +z [rad], in (-pi, pi].
  double yaw() const { return yaw_of(orientation); }

  /// Pose of the box frame in its parent frame (box -> parent).
  Transform pose() const { return make_transform(center, orientation); }
  /// The same physical box expressed in another frame: T maps this box's frame to the new one.
  Box transformed(const Transform& T) const;
  /// Coordinates of a point in the box frame (x along the length).
  Eigen::Vector3d to_local(const Eigen::Vector3d& p) const;

  /// Devkit points-in-box rule: |x| <= l/2, |y| <= w/2, |z| <= h/2 in the box frame (boundaries
  /// inside), with the box's size scaled by wlh_factor.
  bool contains(const Eigen::Vector3d& p, double wlh_factor = 1.0) const;

  /// The 8 corners. Order: the 4 of the top face (z = +h/2) then the bottom face, each face going
  /// (+l/2,+w/2), (+l/2,-w/2), (-l/2,-w/2), (-l/2,+w/2) in the box frame.
  std::array<Eigen::Vector3d, 8> corners() const;
  /// Bird's-eye footprint: the 4 xy corners of an upright box (rotation about z only),
  /// counter-clockwise, starting at front-left (+l/2, +w/2).
  std::array<Eigen::Vector2d, 4> bev_footprint() const;

  /// True when every field is finite, every size > 0 and the quaternion has unit norm.
  bool is_valid() const;
};

/// Number of points inside the box (devkit rule). xyz: 3 x N, same frame as the box.
int count_points_in_box(const Box& box, const Eigen::Matrix3Xd& xyz, double wlh_factor = 1.0);
/// Mask of the points inside the box (devkit rule).
std::vector<bool> points_in_box(const Box& box, const Eigen::Matrix3Xd& xyz, double wlh_factor = 1.0);

/// Indices of the points whose box-frame coordinates lie strictly inside (lo, hi) on every axis:
/// the search-region crop of the reference trackers (e.g. [-4.8, 4.8]^2 x [-1.5, 1.5] for Car).
std::vector<int> crop_indices_in_box_frame(const Box& box, const Eigen::Matrix3Xd& xyz,
                                           const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

/// Indices of the points strictly inside the axis-aligned box [center - half, center + half]
/// (the P2P GT crop of +-10 m).
std::vector<int> crop_indices_axis_aligned(const Eigen::Vector3d& center, const Eigen::Vector3d& half,
                                           const Eigen::Matrix3Xd& xyz);

}  // namespace sot

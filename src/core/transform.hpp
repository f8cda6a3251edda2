#pragma once
// Rigid transforms with the nuScenes conventions: translation [x, y, z] in metres and rotation as a
// unit quaternion [w, x, y, z]. A2B maps coordinates in frame A to frame B (p_B = A2B * p_A), so a
// calibrated_sensor record is sensor2ego and an ego_pose record is ego2global.
#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sot {

using Transform = Eigen::Isometry3d;

/// Quaternion from nuScenes order [w, x, y, z], normalised. Throws std::invalid_argument when the
/// norm is not finite or is far from 1 (|norm - 1| > 1e-3): such a record is corrupt.
Eigen::Quaterniond quaternion_wxyz(const std::array<double, 4>& q);
std::array<double, 4> to_wxyz(const Eigen::Quaterniond& q);
/// The one rule for the rotation of a box read from a file (annotation tables, tracker records):
/// a quaternion already unit to 1e-12 is kept bit for bit, any other is normalised as by
/// quaternion_wxyz (same errors). The rule is idempotent, so a box written with round-trip
/// precision and read back is the identical box, whichever path read it first.
Eigen::Quaterniond box_rotation_wxyz(const std::array<double, 4>& q);

/// The transform of a calibrated_sensor or ego_pose record.
Transform make_transform(const std::array<double, 3>& translation, const std::array<double, 4>& rotation_wxyz);
Transform make_transform(const Eigen::Vector3d& translation, const Eigen::Quaterniond& rotation);

/// 4x4 row-major homogeneous matrix <-> Transform (the form of frame.json and mmdet3d infos).
Transform from_matrix(const Eigen::Matrix4d& m);

/// Rotation about +z by yaw [rad].
Eigen::Quaterniond yaw_quaternion(double yaw);
/// Heading of a rotation: the angle of its local +x axis projected on the xy plane [rad], in (-pi, pi].
double yaw_of(const Eigen::Quaterniond& q);
/// Wraps an angle to (-pi, pi].
double wrap_angle(double a);

/// sensor -> ego -> global: the chain used for every lidar point and box of the protocol.
inline Transform sensor_to_global(const Transform& ego2global, const Transform& sensor2ego) {
  return ego2global * sensor2ego;
}

}  // namespace sot

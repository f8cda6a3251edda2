#pragma once
// A hand-made frame with one camera (looking along the lidar's +x) whose lidar, ego and camera
// poses all differ, for the camera model's tests (tests/contracts) and the cue generator's (tests/cues).
#include <Eigen/Geometry>

#include "src/contracts/frame.hpp"
#include "src/core/token.hpp"
#include "src/core/transform.hpp"

namespace sot::testing {

inline contracts::Frame camera_test_frame() {
  contracts::Frame f;
  f.lidar_token = make_token("cue-test-lidar", 1);
  f.lidar2ego = make_transform(Eigen::Vector3d(0.9, 0.0, 1.8), yaw_quaternion(0.02));
  f.ego2global = make_transform(Eigen::Vector3d(400.0, 1100.0, 0.0), yaw_quaternion(1.1));
  contracts::CameraView cam;
  cam.channel = "CAM_FRONT";
  cam.sample_data_token = make_token("cue-test-cam", 1);
  cam.width = 1600;
  cam.height = 900;
  cam.intrinsic << 1266.4, 0, 816.3, 0, 1266.4, 491.5, 0, 0, 1;
  // Camera axes: z forward = ego +x, x right = ego -y, y down = ego -z.
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  cam.sensor2ego = make_transform(Eigen::Vector3d(1.7, 0.0, 1.5), Eigen::Quaterniond(R));
  // The ego moved 0.3 m forward between the LiDAR and camera timestamps.
  cam.ego2global = f.ego2global * make_transform(Eigen::Vector3d(0.3, 0.0, 0.0), Eigen::Quaterniond::Identity());
  f.cameras.push_back(cam);
  return f;
}

}  // namespace sot::testing

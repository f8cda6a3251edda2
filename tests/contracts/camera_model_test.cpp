// The camera model (src/contracts/camera_model.hpp): lifting a pixel and projecting it back, and
// the ego motion between the LiDAR and the camera timestamps inside the chain.
#include <gtest/gtest.h>

#include "src/contracts/camera_model.hpp"
#include "tests/support/camera_test_frame.hpp"

namespace {

using sot::contracts::CameraModel;

TEST(CameraModel, LiftedPixelReprojectsToIt) {
  const auto f = sot::testing::camera_test_frame();
  for (const int scale : {1, 2}) {
    const CameraModel cam = CameraModel::of(f, f.cameras[0], 1600 / scale, 900 / scale);
    for (const double u : {0.5, 100.25, 799.5, 1599.5 / scale}) {
      for (const double v : {0.5, 450.75 / scale, 899.5 / scale}) {
        for (const double d : {0.5, 7.0, 63.0}) {
          const Eigen::Vector3d back = cam.project(cam.lift(u, v, d));
          EXPECT_NEAR(back.x(), u, 1e-3);
          EXPECT_NEAR(back.y(), v, 1e-3);
          EXPECT_NEAR(back.z(), d, 1e-9);
        }
      }
    }
  }
}

TEST(CameraModel, ChainIncludesTheEgoMotion) {
  const auto f = sot::testing::camera_test_frame();
  const CameraModel cam = CameraModel::of(f, f.cameras[0]);
  // A point at ego (20.9, 0, 1.5) at the LiDAR time.
  const Eigen::Vector3d p = f.lidar2ego.inverse() * Eigen::Vector3d(20.9, 0.0, 1.5);
  EXPECT_NEAR(cam.project(p).z(), 20.9 - 0.3 - 1.7, 1e-9);  // 18.9: ego x minus motion minus camera x
}

}  // namespace

// Ray-casting oracles for the LiDAR simulator and the primitive intersections: hand-computed
// distances, a wall at known distance seen on the expected rings, ground hits at h / tan(elevation),
// no-return rays at the (motion-compensated) sensor origin, and the binned caster against a
// brute-force loop over every primitive.
#include <gtest/gtest.h>

#include <cmath>

#include "datasets/synth/lidar.hpp"
#include "datasets/synth/random.hpp"
#include "datasets/synth/world.hpp"

namespace {

using sot::synth::Primitive;
using Eigen::Vector3d;

Primitive make(Primitive::Kind kind, const Vector3d& c, const Vector3d& half, double yaw = 0.0) {
  Primitive p;
  p.kind = kind;
  p.pose = sot::make_transform(c, sot::yaw_quaternion(yaw));
  p.half_extents = half;
  return p;
}

TEST(Intersect, HandComputedDistances) {
  const Vector3d o(0, 0, 0), x(1, 0, 0);
  EXPECT_NEAR(sot::synth::intersect(make(Primitive::Kind::Cuboid, {5, 0, 0}, {0.5, 0.5, 0.5}), o, x), 4.5, 1e-12);
  EXPECT_NEAR(sot::synth::intersect(make(Primitive::Kind::Cuboid, {5, 0, 0}, {0.5, 0.5, 0.5}, M_PI / 4), o, x), 5 - std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(sot::synth::intersect(make(Primitive::Kind::Cylinder, {5, 0, 0}, {1, 1, 2}), o, x), 4.0, 1e-12);
  EXPECT_NEAR(sot::synth::intersect(make(Primitive::Kind::Ellipsoid, {10, 0, 0}, {2, 1, 1}), o, x), 8.0, 1e-12);
  // Cylinder cap from above: axis z, top at z = 3.
  EXPECT_NEAR(sot::synth::intersect(make(Primitive::Kind::Cylinder, {0, 0, 0}, {1, 1, 3}), {0.2, 0, 10}, {0, 0, -1}), 7.0, 1e-12);
  // Misses are negative; from inside, the exit distance.
  EXPECT_LT(sot::synth::intersect(make(Primitive::Kind::Cuboid, {5, 3, 0}, {0.5, 0.5, 0.5}), o, x), 0.0);
  EXPECT_LT(sot::synth::intersect(make(Primitive::Kind::Cylinder, {-5, 0, 0}, {1, 1, 1}), o, x), 0.0);
  EXPECT_LT(sot::synth::intersect(make(Primitive::Kind::Ellipsoid, {5, 0, 2.5}, {2, 2, 2}), o, x), 0.0);
  EXPECT_NEAR(sot::synth::intersect(make(Primitive::Kind::Cuboid, {0, 0, 0}, {2, 1, 1}), o, x), 2.0, 1e-12);
}

// A level sensor 1.84 m above the ground with no ego body, standing still.
sot::synth::Rig level_rig() {
  sot::synth::Rig rig = sot::synth::nuscenes_rig();
  rig.lidar_translation = {0.0, 0.0, 1.84};
  rig.lidar_rotation = {1, 0, 0, 0};
  rig.ego_body.clear();
  return rig;
}

sot::synth::LidarParams exact_params() {
  sot::synth::LidarParams p;
  p.range_noise_m = 0.0;
  p.dropout_prob = 0.0;
  p.detection_range_m = 1e6;  // every surface returns
  p.simulate_rotation = false;
  return p;
}

int step_towards(const sot::synth::LidarSimulator& lidar, double az) {
  int best = 0;
  for (int j = 0; j < lidar.steps(); ++j)
    if (std::abs(std::remainder(lidar.azimuth(j) - az, 2 * M_PI)) < std::abs(std::remainder(lidar.azimuth(best) - az, 2 * M_PI))) best = j;
  return best;
}

TEST(LidarOracle, WallAtKnownDistanceOnExpectedRingsAndGroundBelow) {
  const auto rig = level_rig();
  const sot::synth::LidarSimulator lidar(exact_params(), rig);
  sot::synth::WorldSnapshot world;
  // Wall face at x = 20 m (0.2 m thick), 100 m wide, 30 m high.
  world.primitives.push_back(make(Primitive::Kind::Cuboid, {20.1, 0, 15}, {0.1, 50, 15}));
  const auto still = [](double) { return sot::Transform(sot::Transform::Identity()); };
  const sot::PointCloud cloud = lidar.scan(world, still, 0.0, nullptr, 1);
  ASSERT_EQ(cloud.size(), 32 * 1084);
  const int j = step_towards(lidar, 0.0);
  const double az = lidar.azimuth(j);
  // The ray of ring k reaches the wall before the ground when 20 / cos(az) < 1.84 / tan(-e): rings 20..31.
  int wall_rings = 0;
  for (int k = 0; k < 32; ++k) {
    const Eigen::Index i = static_cast<Eigen::Index>(j) * 32 + k;
    EXPECT_EQ(cloud.ring[static_cast<std::size_t>(i)], static_cast<float>(k));
    const double e = lidar.elevation(k);
    const Vector3d p = cloud.xyz.col(i);
    const bool expect_wall = e >= 0 || 20.0 / std::cos(az) < 1.84 / std::tan(-e);
    if (expect_wall) {
      ++wall_rings;
      EXPECT_NEAR(p.x(), 20.0, 1e-4) << "ring " << k;
      EXPECT_NEAR(p.norm(), 20.0 / (std::cos(e) * std::cos(az)), 1e-3) << "ring " << k;
    } else {
      EXPECT_NEAR(p.z(), -1.84, 1e-4) << "ring " << k;
      EXPECT_NEAR(p.head<2>().norm(), 1.84 / std::tan(-e), 1e-3) << "ring " << k;
    }
  }
  EXPECT_EQ(wall_rings, 12);  // rings 20..31 (elevation >= -4.0 deg)
  // Looking away from the wall, rays above the horizon have no return: stored at the sensor origin.
  const int back = step_towards(lidar, M_PI);
  for (int k = 24; k < 32; ++k) EXPECT_EQ(cloud.xyz.col(static_cast<Eigen::Index>(back) * 32 + k).norm(), 0.0) << "ring " << k;
}

TEST(LidarOracle, NoReturnPointsAreTheOriginAtFiringTimeWhenTheEgoMoves) {
  const auto rig = level_rig();
  auto params = exact_params();
  params.simulate_rotation = true;
  const sot::synth::LidarSimulator lidar(params, rig);
  const sot::synth::WorldSnapshot empty;
  const double v = 10.0;  // m/s along +x
  const auto moving = [v](double t) { return sot::make_transform(Vector3d(v * t, 0, 0), Eigen::Quaterniond::Identity()); };
  const sot::PointCloud cloud = lidar.scan(empty, moving, 2.0, nullptr, 1);
  for (int j : {0, 500, 1083}) {
    const double dt = params.sweep_duration_s * (1083 - j) / 1084.0;
    const Vector3d p = cloud.xyz.col(static_cast<Eigen::Index>(j) * 32 + 31);  // highest ring: sky
    EXPECT_NEAR(p.x(), -v * dt, 1e-6) << "step " << j;
    EXPECT_NEAR(p.y(), 0.0, 1e-9);
  }
}

// The binned caster must find exactly the hits of a loop over every primitive.
TEST(LidarOracle, BinnedCastingEqualsBruteForce) {
  const auto rig = level_rig();
  const sot::synth::LidarSimulator lidar(exact_params(), rig);
  sot::synth::Rng rng(7);
  sot::synth::WorldSnapshot world;
  for (int i = 0; i < 300; ++i) {
    const double r = rng.uniform(2, 90), a = rng.uniform(-M_PI, M_PI);
    const auto kind = static_cast<Primitive::Kind>(rng.integer(0, 2));
    world.primitives.push_back(make(kind, {r * std::cos(a), r * std::sin(a), rng.uniform(0, 6)},
                                    {rng.uniform(0.1, 3), rng.uniform(0.1, 3), rng.uniform(0.1, 3)}, rng.uniform(-M_PI, M_PI)));
  }
  const auto still = [](double) { return sot::Transform(sot::Transform::Identity()); };
  const sot::PointCloud cloud = lidar.scan(world, still, 0.0, nullptr, 1);
  const Vector3d o(0, 0, 1.84);
  int checked = 0;
  for (int j = 0; j < 1084; j += 3) {
    for (int k = 0; k < 32; ++k) {
      const double e = lidar.elevation(k), az = lidar.azimuth(j);
      const Vector3d d(std::cos(e) * std::cos(az), std::cos(e) * std::sin(az), std::sin(e));
      double best = 100.0;
      if (d.z() < 0) best = std::min(best, -o.z() / d.z());
      for (const auto& p : world.primitives) {
        const double t = sot::synth::intersect(p, o, d, 1e-3);
        if (t > 0 && t < best) best = t;
      }
      const Vector3d got = cloud.xyz.col(static_cast<Eigen::Index>(j) * 32 + k);
      if (best >= 100.0) {
        EXPECT_EQ(got.norm(), 0.0);
      } else {
        EXPECT_NEAR(got.norm(), best, 1e-4) << "step " << j << " ring " << k;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 10000);
}

TEST(LidarOracle, RealRigScanHasTheRealLayout) {
  const sot::synth::LidarSimulator lidar(sot::synth::LidarParams{}, sot::synth::nuscenes_rig());
  sot::synth::WorldSnapshot world;
  const auto still = [](double) { return sot::Transform(sot::Transform::Identity()); };
  const sot::PointCloud cloud = lidar.scan(world, still, 0.0, nullptr, 3);
  ASSERT_EQ(cloud.size(), 34688);
  std::vector<int> per_ring(32, 0);
  int near = 0;
  for (Eigen::Index i = 0; i < cloud.size(); ++i) {
    per_ring[static_cast<std::size_t>(cloud.ring[static_cast<std::size_t>(i)])]++;
    near += cloud.xyz.col(i).norm() < 1.0;
    EXPECT_GE(cloud.intensity[static_cast<std::size_t>(i)], 0.0f);
    EXPECT_LE(cloud.intensity[static_cast<std::size_t>(i)], 255.0f);
  }
  for (int n : per_ring) EXPECT_EQ(n, 1084);
  // The lowest rings hit the ego's roof within 1 m of the sensor; ring 16 (-9.3 deg) never does.
  int roof0 = 0, roof16 = 0;
  for (int j = 0; j < 1084; ++j) {
    roof0 += cloud.xyz.col(j * 32 + 0).norm() < 1.0;
    roof16 += cloud.xyz.col(j * 32 + 16).norm() > 0.0 && cloud.xyz.col(j * 32 + 16).norm() < 1.0;
  }
  EXPECT_GT(roof0, 600);
  EXPECT_EQ(roof16, 0);
  EXPECT_GT(near, 1084 * 12);  // the sky rings (no returns) and roof hits
}

}  // namespace

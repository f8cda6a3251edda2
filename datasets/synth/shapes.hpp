#pragma once
// Geometric primitives the generated world is built of. Agents are a few category-specific
// primitives (a car is a body and a cabin, a pedestrian a torso, head and legs, ...), not their
// annotation cuboid; the ground, buildings, walls, poles and vegetation are primitives too. Both
// the LiDAR ray caster and the camera renderer consume this one representation.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "src/core/transform.hpp"

namespace sot::synth {

struct Primitive {
  enum class Kind : std::uint8_t { Cuboid, Cylinder, Ellipsoid };
  Kind kind = Kind::Cuboid;
  /// primitive frame -> global. Cuboid: centred, half extents along x, y, z. Cylinder: axis along
  /// local z, radius half_extents.x() (y ignored), half height half_extents.z(). Ellipsoid: semi-axes.
  Transform pose = Transform::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Constant(0.5);
  std::int32_t object = -1;   ///< id of the agent it belongs to (index into the frame's agents), -1 = static world
  float reflectivity = 0.2f;  ///< 0..1, scales the LiDAR intensity and the image shade
  std::uint8_t color[3] = {128, 128, 128};  ///< base colour for the camera image (BGR)
};

/// A ray hit: distance along the unit direction [m] and the primitive's index, or none.
struct RayHit {
  double distance = -1.0;
  std::int32_t primitive = -1;
  bool hit() const { return primitive >= 0; }
};

/// Distance along a unit-direction ray to the first intersection with the primitive (t > t_min),
/// or a negative number when the ray misses.
double intersect(const Primitive& p, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min = 1e-6);
/// The same test with the ray already in the primitive's own frame (for callers that cache the inverse pose).
double intersect_local(Primitive::Kind kind, const Eigen::Vector3d& half_extents, const Eigen::Vector3d& origin,
                       const Eigen::Vector3d& direction, double t_min = 1e-6);
/// Radius of a sphere about the primitive's centre that contains it [m].
double bounding_radius(const Primitive& p);
/// Unit outward surface normal (global frame) at a point on (or near) the primitive's surface.
Eigen::Vector3d outward_normal(const Primitive& p, const Eigen::Vector3d& point);

/// The frame's world: every primitive at one instant, in the global frame, with the ground as
/// the horizontal plane z = ground_z.
struct WorldSnapshot {
  std::vector<Primitive> primitives;
  double ground_z = 0.0;
};

}  // namespace sot::synth

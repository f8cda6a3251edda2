#pragma once
// The world of one generated scene: a road layout (straight and curved roads, intersections,
// sidewalks, parking lanes and lots), static occluders (buildings, walls, poles, trees) and agents
// of every tracking category plus ignored ones (barriers, cones), each built of a few
// category-specific primitives and moving along a path in time. Everything is in the global frame;
// times are seconds from the scene start.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "datasets/synth/agent_motion.hpp"
#include "datasets/synth/config.hpp"
#include "datasets/synth/path.hpp"
#include "datasets/synth/shapes.hpp"
#include "src/core/box.hpp"

namespace sot::synth {

enum class Ground : std::uint8_t { Open = 0, Road = 1, Sidewalk = 2, ParkingLot = 3 };

struct Road {
  Polyline center;
  int lanes_per_direction = 1;
  double lane_width = 3.4;
  std::array<double, 2> parking{0.0, 0.0};  ///< parking-lane width on the right [0] and left [1] side [m]
  double sidewalk = 3.0;                    ///< sidewalk width [m]
  /// Half width of the carriageway (lanes + parking lane) on a side (0 = right, 1 = left) [m].
  double carriage_half(int side) const { return lanes_per_direction * lane_width + parking[side]; }
  double outer_half(int side) const { return carriage_half(side) + sidewalk; }
  double max_outer_half() const { return std::max(outer_half(0), outer_half(1)); }
};

/// Ground material on a regular grid (for the LiDAR intensity of ground returns).
class GroundMap {
 public:
  GroundMap() = default;
  GroundMap(Eigen::Vector2d lo, Eigen::Vector2d hi, double cell);
  Ground at(double x, double y) const;
  void set(double x, double y, Ground g);
  double cell() const { return cell_; }
  const Eigen::Vector2d& origin() const { return lo_; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }

 private:
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero();
  double cell_ = 0.5;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint8_t> cells_;
};

/// LiDAR reflectivity of a ground material (0..1).
float ground_reflectivity(Ground g);

enum class Behaviour : std::uint8_t { Driving, Parked, Walking, Standing, Riding, Static };

struct Agent {
  std::string category;        ///< nuScenes category name, e.g. vehicle.car
  std::string segmentor_class; ///< nuImages class of the simulated segmentor, "" if none
  Behaviour behaviour = Behaviour::Static;
  bool with_rider = false;     ///< bicycles / motorcycles
  Eigen::Vector3d wlh = Eigen::Vector3d::Ones();  ///< box size [w, l, h] [m]
  Polyline path;               ///< the centre of the box follows this path
  Motion motion;               ///< arc length along the path over time
  double s_shift = 0.0;        ///< added to motion.s(t) (towed trailers share the truck's motion)
  double yaw_offset = 0.0;     ///< added to the path heading [rad] (parked / standing agents)
  bool clamp_to_path = false;  ///< stop at the path's end
  LateralProfile lateral;      ///< sideways offset from the path over arc length (lane wander, lane changes, pulling out)
  Trajectory trajectory;       ///< when set: the pose over time (random walks of pedestrians, cyclists), instead of path + motion
  /// Where a parked / standing agent stands (road index, side 0 = right / 1 = left, arc length and
  /// signed lateral offset from the road centre), so it can be turned into a mover; road = -1: elsewhere.
  int road = -1, side = 0;
  double road_s = 0.0, road_lateral = 0.0;
  std::vector<Primitive> parts;  ///< shape in the box frame (x forward, y left, z up, origin at the box centre)

  double s(double t) const;
  /// Annotation box at time t, global frame (upright; bottom on the ground z = 0).
  Box box_at(double t) const;
  /// Speed of the box centre at time t, a central difference over +-0.25 s [m/s].
  double speed(double t) const;
  bool moving_behaviour() const { return behaviour == Behaviour::Driving || behaviour == Behaviour::Walking || behaviour == Behaviour::Riding; }
  /// nuScenes attribute names at time t.
  std::vector<std::string> attributes(double t) const;
};

struct SceneWorld {
  std::vector<Road> roads;         ///< roads[0] is the ego's route
  GroundMap ground;
  std::vector<Primitive> statics;  ///< buildings, walls, poles, trees (object = -1)
  std::vector<Agent> agents;
  Polyline ego_path;               ///< the ego's lane
  Motion ego_motion;
  double ground_z = 0.0;

  /// ego -> global at time t (ego frame: x forward, y left, z up; origin on the ground).
  Transform ego_pose(double t) const;
  /// The world at time t: statics and agent primitives whose bounding spheres come within
  /// `radius` of `centre` (horizontal). Agent primitives carry object = agent index.
  WorldSnapshot snapshot(double t, const Eigen::Vector2d& centre, double radius) const;
};

/// Builds a scene's world (deterministic in seed) for a scene of `duration_s` seconds.
SceneWorld build_scene_world(const WorldParams& params, std::uint64_t seed, double duration_s, const MotionParams& motion = {});

/// The primitives of an agent of a nuScenes category and size, in the box frame.
class Rng;
std::vector<Primitive> agent_parts(const std::string& category, const Eigen::Vector3d& wlh, bool with_rider, Rng& rng);
/// nuImages segmentor class of a nuScenes category ("" when the segmentor has none).
std::string segmentor_class_of(const std::string& category);

}  // namespace sot::synth

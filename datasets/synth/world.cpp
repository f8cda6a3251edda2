#include "datasets/synth/world.hpp"

#include <algorithm>
#include <cmath>

#include "datasets/nuscenes/protocol_data.hpp"
#include "datasets/synth/random.hpp"

namespace sot::synth {

// ---------------------------------------------------------------- agents

double Agent::s(double t) const {
  double s = motion.s(t) + s_shift;
  if (clamp_to_path) s = std::clamp(s, 0.0, path.length());
  return s;
}

Box Agent::box_at(double t) const {
  Pose2 p;
  if (!trajectory.empty()) {
    p = trajectory.at(t);
  } else {
    const double st = s(t);
    p = lateral.empty() ? path.at(st) : path.at_smooth(st);
    if (!lateral.empty()) {
      p.position += lateral.at(st) * Eigen::Vector2d(-std::sin(p.heading), std::cos(p.heading));
      p.heading += std::atan(lateral.slope(st));
    }
  }
  return Box::from_yaw(Eigen::Vector3d(p.position.x(), p.position.y(), 0.5 * wlh.z()), wlh, wrap_angle(p.heading + yaw_offset));
}

double Agent::speed(double t) const {
  if (!trajectory.empty()) return (trajectory.at(t + 0.25).position - trajectory.at(t - 0.25).position).norm() / 0.5;
  if (clamp_to_path) return std::abs(s(t + 0.25) - s(t - 0.25)) / 0.5;
  return motion.speed(t);
}

std::vector<std::string> Agent::attributes(double t) const {
  const double v = speed(t);
  if (category.rfind("human.pedestrian", 0) == 0) return {v > 0.2 ? "pedestrian.moving" : "pedestrian.standing"};
  if (category == "vehicle.bicycle" || category == "vehicle.motorcycle")
    return {with_rider ? "cycle.with_rider" : "cycle.without_rider"};
  if (category.rfind("vehicle.", 0) == 0) {
    if (behaviour == Behaviour::Parked) return {"vehicle.parked"};
    return {v > 0.3 ? "vehicle.moving" : "vehicle.stopped"};
  }
  return {};
}

// ---------------------------------------------------------------- ground

GroundMap::GroundMap(Eigen::Vector2d lo, Eigen::Vector2d hi, double cell) : lo_(lo), cell_(cell) {
  nx_ = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / cell)));
  ny_ = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / cell)));
  cells_.assign(static_cast<std::size_t>(nx_) * ny_, 0);
}

Ground GroundMap::at(double x, double y) const {
  const int ix = static_cast<int>(std::floor((x - lo_.x()) / cell_)), iy = static_cast<int>(std::floor((y - lo_.y()) / cell_));
  if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return Ground::Open;
  return static_cast<Ground>(cells_[static_cast<std::size_t>(iy) * nx_ + ix]);
}

void GroundMap::set(double x, double y, Ground g) {
  const int ix = static_cast<int>(std::floor((x - lo_.x()) / cell_)), iy = static_cast<int>(std::floor((y - lo_.y()) / cell_));
  if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return;
  cells_[static_cast<std::size_t>(iy) * nx_ + ix] = static_cast<std::uint8_t>(g);
}

float ground_reflectivity(Ground g) {
  switch (g) {
    case Ground::Road: return 0.055f;
    case Ground::Sidewalk: return 0.11f;
    case Ground::ParkingLot: return 0.065f;
    case Ground::Open: return 0.09f;
  }
  return 0.08f;
}

// ---------------------------------------------------------------- snapshot

Transform SceneWorld::ego_pose(double t) const {
  const Pose2 p = ego_path.at(ego_motion.s(t));
  return make_transform(Eigen::Vector3d(p.position.x(), p.position.y(), ground_z), yaw_quaternion(p.heading));
}

WorldSnapshot SceneWorld::snapshot(double t, const Eigen::Vector2d& centre, double radius) const {
  WorldSnapshot snap;
  snap.ground_z = ground_z;
  for (const auto& p : statics) {
    if ((p.pose.translation().head<2>() - centre).norm() - bounding_radius(p) <= radius) snap.primitives.push_back(p);
  }
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const Agent& a = agents[i];
    const Box box = a.box_at(t);
    if ((box.center.head<2>() - centre).norm() - 0.5 * a.wlh.norm() > radius) continue;
    const Transform pose = box.pose();
    for (Primitive part : a.parts) {
      part.pose = pose * part.pose;
      part.object = static_cast<std::int32_t>(i);
      snap.primitives.push_back(part);
    }
  }
  return snap;
}

// ---------------------------------------------------------------- layout

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

Vector2d dir(double h) { return {std::cos(h), std::sin(h)}; }
Vector2d left_of(double h) { return {-std::sin(h), std::cos(h)}; }

Polyline reversed(const Polyline& p) {
  std::vector<Vector2d> pts(p.points().rbegin(), p.points().rend());
  return Polyline(std::move(pts));
}

Polyline straight_line(const Vector2d& from, double heading, double length) {
  return PathBuilder({from, heading}).straight(length).build();
}

Polyline still_path(const Vector2d& at, double heading) { return straight_line(at, heading, 1.0); }

struct Builder {
  const WorldParams& P;
  const MotionParams& M;
  Rng rng;
  double duration;
  SceneWorld w;
  GroundMap occupied;  // 1 where a building, lot or static object stands
  std::vector<std::pair<Pose2, double>> crosswalks;  // centre pose across the route, length

  Builder(const WorldParams& p, const MotionParams& m, std::uint64_t seed, double d) : P(p), M(m), rng(seed), duration(d) {}

  // ---- sizes
  Vector3d size_of(const std::string& category) {
    const auto& tax = nuscenes::taxonomy();
    Vector3d mean(0.6, 2.0, 1.0);
    const std::string track = tax.tracking_category(category);
    if (!track.empty()) mean = tax.mean_size_wlh.at(track);
    else if (category == "movable_object.barrier") mean = {0.55, 2.2, 1.0};
    else if (category == "movable_object.trafficcone") mean = {0.42, 0.42, 0.95};
    else if (category == "vehicle.construction") mean = {2.8, 6.4, 3.2};
    else if (category.rfind("vehicle.emergency", 0) == 0) mean = tax.mean_size_wlh.at("Car");
    if (category == "human.pedestrian.child") mean = {0.5, 0.5, 1.25};
    Vector3d s;
    for (int i = 0; i < 3; ++i) s[i] = mean[i] * std::clamp(rng.normal(1.0, P.size_sd), 0.75, 1.3);
    return s;
  }

  Agent make_agent(const std::string& category, Behaviour b, bool rider = false, bool tractor = false) {
    Agent a;
    a.category = category;
    a.segmentor_class = segmentor_class_of(category);
    a.behaviour = b;
    a.with_rider = rider;
    a.wlh = size_of(category);
    if (rider && category == "vehicle.bicycle") a.wlh.z() = std::max(a.wlh.z() * 1.3, 1.5);
    a.parts = agent_parts(category, a.wlh, tractor || rider, rng);
    return a;
  }

  bool on_other_carriageway(const Vector2d& q, std::size_t self, double margin) const {
    for (std::size_t j = 0; j < w.roads.size(); ++j) {
      if (j == self) continue;
      const Road& r = w.roads[j];
      if (r.center.distance(q) < std::max(r.carriage_half(0), r.carriage_half(1)) + margin) return true;
    }
    return false;
  }

  bool on_any_road_or_sidewalk(const Vector2d& q) const {
    const Ground g = w.ground.at(q.x(), q.y());
    return g == Ground::Road || g == Ground::Sidewalk;
  }

  // ---- route and roads
  void build_roads() {
    const double start_h = rng.uniform(-M_PI, M_PI);
    const Vector2d start(rng.uniform(300, 1800), rng.uniform(300, 1800));
    PathBuilder pb({start, start_h});
    const double ego_start = 130.0;
    const double needed = ego_start + P.ego_speed_max_mps * duration + 160.0;
    pb.straight(rng.uniform(170, 230));
    std::vector<Road> cross;
    Road route;
    route.lanes_per_direction = rng.integer(1, P.max_lanes_per_direction);
    route.lane_width = P.lane_width_m;
    auto new_cross_road = [&](Polyline c) {
      Road r;
      r.center = std::move(c);
      r.lanes_per_direction = rng.integer(1, P.max_lanes_per_direction);
      r.lane_width = P.lane_width_m;
      cross.push_back(r);
    };
    const double half_lane_total = route.lanes_per_direction * P.lane_width_m;
    int turns = 0;
    while (pb.length() < needed) {
      const double u = rng.uniform();
      if (u < P.turn_prob && turns < 2) {
        const Pose2 a = pb.pose();
        const double sign = rng.chance(0.5) ? 1.0 : -1.0;
        pb.arc(rng.uniform(half_lane_total + 7.0, half_lane_total + 12.0), sign * M_PI / 2);
        const Pose2 b = pb.pose();
        // The intersection: both straights continue beyond the corner.
        const double lc = P.cross_street_half_length_m;
        new_cross_road(straight_line(a.position, a.heading, lc));
        new_cross_road(straight_line(b.position - dir(b.heading) * lc, b.heading, lc));
        pb.straight(rng.uniform(70, 160));
        ++turns;
      } else if (u < P.turn_prob + P.curve_prob) {
        pb.arc(rng.uniform(70, 200), (rng.chance(0.5) ? 1 : -1) * rng.uniform(0.2, 0.6));
      } else {
        const double len = rng.uniform(60, 160);
        if (rng.chance(std::min(1.0, len / P.cross_street_spacing_m))) {
          const double at = rng.uniform(0.3, 0.7) * len;
          const Pose2 p = PathBuilder(pb.pose()).straight(at).pose();
          const double lc = P.cross_street_half_length_m;
          const double h = p.heading + M_PI / 2;
          new_cross_road(straight_line(p.position - dir(h) * lc, h, 2 * lc));
          crosswalks.push_back({p, 0.0});
        }
        pb.straight(len);
      }
    }
    route.center = pb.build();
    w.roads.push_back(route);
    for (auto& r : cross) w.roads.push_back(r);
    for (Road& r : w.roads) {
      r.sidewalk = rng.uniform(P.sidewalk_width_min_m, P.sidewalk_width_max_m);
      for (int side = 0; side < 2; ++side) r.parking[side] = rng.chance(P.parking_lane_prob) ? P.parking_lane_width_m : 0.0;
    }
    // Crosswalks across the route on both sides of each cross street.
    std::vector<std::pair<Pose2, double>> cw;
    for (std::size_t k = 0; k < crosswalks.size() && k + 1 < w.roads.size(); ++k) {
      const Pose2 p = crosswalks[k].first;
      for (double side : {-1.0, 1.0}) {
        const double off = side * (w.roads[1 + k].max_outer_half() + 1.5);
        cw.push_back({{p.position + dir(p.heading) * off, p.heading}, 2 * w.roads[0].max_outer_half()});
      }
    }
    crosswalks = cw;
    // The ego's lane and motion.
    const int ego_lane = rng.integer(0, route.lanes_per_direction - 1);
    w.ego_path = w.roads[0].center.offset(-(ego_lane + 0.5) * P.lane_width_m);
    w.ego_motion = ego_motion(ego_start);
  }

  SpeedProfile cruise_profile(double v_max, double stationary_prob, double stop_prob) {
    SpeedProfile prof;
    const double u = rng.uniform();
    if (u < stationary_prob) {
      prof.knots = {{0.0, 0.0}};
      return prof;
    }
    const double v0 = rng.uniform(std::min(3.0, v_max), v_max);
    if (u < stationary_prob + stop_prob) {
      // Cruise with speed changes, brake for a red light (queue), wait, drive off, cruise again.
      const double t_a = rng.uniform(1.0, 0.6 * duration);
      cruise_knots(prof, -1.0, v0, t_a, v_max);
      const double v_a = prof.knots.back().second, t_stop = t_a + v_a / 2.0, t_go = t_stop + rng.uniform(2.0, 7.0);
      prof.knots.push_back({t_stop, 0.0});
      prof.knots.push_back({t_go, 0.0});
      cruise_knots(prof, t_go + v0 / 1.5, v0, duration + 1.0, v_max);
    } else if (u < stationary_prob + 1.5 * stop_prob) {
      const double t_go = rng.uniform(0.5, 0.5 * duration);  // waits at a light, then drives off
      prof.knots = {{t_go, 0.0}};
      cruise_knots(prof, t_go + v0 / 1.5, v0, duration + 1.0, v_max);
    } else {
      cruise_knots(prof, -1.0, v0, duration + 1.0, v_max);
    }
    return prof;
  }

  // Appends cruise knots from (t, v) to t_end: every 3-7 s the speed changes by N(0, sd), within
  // 1..v_max and at most 60% of the acceleration limit (drivers speed up and brake).
  void cruise_knots(SpeedProfile& prof, double t, double v, double t_end, double v_max) {
    prof.knots.push_back({t, v});
    for (;;) {
      const double dt = rng.uniform(3.0, 7.0), dv_max = 0.6 * M.vehicle_max_accel_mps2 * dt;
      if (t + dt >= t_end) break;
      v = std::clamp(v + std::clamp(rng.normal(0.0, M.speed_change_sd_mps), -dv_max, dv_max), std::min(1.0, v_max), v_max);
      t += dt;
      prof.knots.push_back({t, v});
    }
    prof.knots.push_back({t_end, v});  // held from here
  }

  // Lateral motion of a vehicle in its lane: wander, and maybe one lane change (2+ lanes per
  // direction; lane 0 is next to the centre line, lane 1 to its right).
  // Lane changes only where the lane stays straight or gently curved (R > 60 m) from the change to
  // the end of the scene, so the vehicle does not take a tight turn from the neighbouring lane.
  LateralProfile lane_motion(const Agent& a, const Polyline& path, const Motion& motion, double s_shift, int lane, int lanes) {
    LateralProfile lat;
    lat.add_wander(rng, M.lane_wander_sd_m * (a.category == "vehicle.motorcycle" ? 2.5 : 1.0));
    if (lanes >= 2 && lane <= 1 && rng.chance(M.lane_change_prob)) {
      const double s_c = s_shift + motion.s(rng.uniform(-2.0, duration));
      if (path.min_radius(s_c, s_shift + motion.s(duration + 1.0) + 10.0) > 60.0)
        lat.add_step(s_c, rng.uniform(30.0, 60.0), lane == 0 ? -P.lane_width_m : P.lane_width_m);
    }
    return lat;
  }

  // A motion along a path whose speed also obeys the curvature limit v <= sqrt(a R).
  Motion curvature_limited(const Polyline& path, double s0, const SpeedProfile& prof) {
    const int n = static_cast<int>(path.length()) + 2;
    std::vector<double> cap(n);
    for (int i = 0; i < n; ++i) cap[i] = std::min(30.0, std::sqrt(P.lateral_accel_mps2 * path.min_radius(i - 1.0, i + 2.0)));
    for (int i = n - 2; i >= 0; --i) cap[i] = std::min(cap[i], std::sqrt(cap[i + 1] * cap[i + 1] + 2 * 2.0));
    for (int i = 1; i < n; ++i) cap[i] = std::min(cap[i], std::sqrt(cap[i - 1] * cap[i - 1] + 2 * 1.5));
    return Motion::integrate(s0, -1.0, duration + 1.0, 0.02, [&](double t, double s) {
      const int i = std::clamp(static_cast<int>(s), 0, n - 1);
      return std::min(prof(t), cap[i]);
    });
  }

  Motion ego_motion(double s0) {
    return curvature_limited(w.ego_path, s0, cruise_profile(P.ego_speed_max_mps, P.ego_stationary_prob, P.ego_stop_prob));
  }

  // ---- ground
  void paint_ground() {
    Vector2d lo = Vector2d::Constant(1e18), hi = Vector2d::Constant(-1e18);
    for (const Road& r : w.roads)
      for (const auto& p : r.center.points()) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    lo -= Vector2d::Constant(110), hi += Vector2d::Constant(110);
    w.ground = GroundMap(lo, hi, 0.5);
    occupied = GroundMap(lo, hi, 1.0);
    for (int pass = 0; pass < 2; ++pass) {
      for (const Road& r : w.roads) {
        const auto& pts = r.center.points();
        for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
          const Vector2d a = pts[i], d = pts[i + 1] - a;
          const double len = d.norm();
          if (len < 1e-9) continue;
          const Vector2d t = d / len, n(-t.y(), t.x());
          const double reach = r.max_outer_half() + 0.5;
          for (double u = 0; u <= len; u += 0.25) {
            for (double v = -reach; v <= reach; v += 0.25) {
              const int side = v < 0 ? 0 : 1;
              const double av = std::abs(v);
              const Vector2d q = a + t * u + n * v;
              if (pass == 0 && av <= r.outer_half(side)) w.ground.set(q.x(), q.y(), Ground::Sidewalk);
              if (pass == 1 && av <= r.carriage_half(side)) w.ground.set(q.x(), q.y(), Ground::Road);
            }
          }
        }
      }
    }
  }

  // A rectangle (centre, heading, length along heading, depth across) is free of roads, sidewalks and other lots.
  bool footprint_free(const Vector2d& c, double h, double len, double depth) const {
    const Vector2d t = dir(h), n = left_of(h);
    const int nu = static_cast<int>(std::ceil(len / 1.5)), nv = static_cast<int>(std::ceil(depth / 1.5));
    for (int i = 0; i <= nu; ++i)
      for (int j = 0; j <= nv; ++j) {
        const Vector2d q = c + t * (len * (i / double(nu) - 0.5)) + n * (depth * (j / double(nv) - 0.5));
        if (on_any_road_or_sidewalk(q) || occupied.at(q.x(), q.y()) != Ground::Open) return false;
      }
    return true;
  }
  void occupy(const Vector2d& c, double h, double len, double depth, GroundMap* paint = nullptr, Ground g = Ground::Open) {
    const Vector2d t = dir(h), n = left_of(h);
    for (double u = -len / 2; u <= len / 2; u += 0.5)
      for (double v = -depth / 2; v <= depth / 2; v += 0.5) {
        const Vector2d q = c + t * u + n * v;
        occupied.set(q.x(), q.y(), Ground::Road);
        if (paint) paint->set(q.x(), q.y(), g);
      }
  }

  void add_static(Primitive::Kind kind, const Vector3d& centre, double yaw, const Vector3d& half, float refl,
                  std::array<std::uint8_t, 3> bgr) {
    Primitive p;
    p.kind = kind;
    p.pose = make_transform(centre, yaw_quaternion(yaw));
    p.half_extents = half;
    p.reflectivity = refl;
    p.color[0] = bgr[0], p.color[1] = bgr[1], p.color[2] = bgr[2];
    w.statics.push_back(p);
  }

  void add_building(const Vector2d& c, double h, double len, double depth) {
    const double height = std::exp(rng.uniform(std::log(P.building_height_min_m), std::log(P.building_height_max_m)));
    static const std::array<std::uint8_t, 3> kFacades[] = {{170, 180, 190}, {120, 140, 160}, {60, 80, 150}, {200, 200, 200}, {110, 110, 100}};
    const bool glass = rng.chance(0.2);
    const auto colour = glass ? std::array<std::uint8_t, 3>{120, 100, 80} : kFacades[rng.integer(0, 4)];
    const float refl = glass ? 0.05f : static_cast<float>(rng.uniform(0.12, 0.3));
    add_static(Primitive::Kind::Cuboid, Vector3d(c.x(), c.y(), height / 2), h, Vector3d(len / 2, depth / 2, height / 2), refl, colour);
    if (rng.chance(0.3) && len > 16 && depth > 12) {  // a tower set back on top
      const double top = height * rng.uniform(0.4, 1.2);
      const Vector2d cc = c - left_of(h) * 0.0;
      add_static(Primitive::Kind::Cuboid, Vector3d(cc.x(), cc.y(), height + top / 2), h, Vector3d(0.35 * len, 0.35 * depth, top / 2), refl,
                 colour);
    }
    occupy(c, h, len, depth);
  }

  void add_tree(const Vector2d& q) {
    const double trunk = rng.uniform(1.8, 3.2), crown_r = rng.uniform(1.5, 3.2), crown_h = rng.uniform(1.6, 3.5);
    add_static(Primitive::Kind::Cylinder, Vector3d(q.x(), q.y(), trunk / 2 + 0.3), 0.0, Vector3d(0.18, 0.18, trunk / 2 + 0.3), 0.15f,
               {40, 60, 90});
    add_static(Primitive::Kind::Ellipsoid, Vector3d(q.x(), q.y(), trunk + crown_h * 0.8), rng.uniform(0, M_PI),
               Vector3d(crown_r, crown_r * rng.uniform(0.8, 1.0), crown_h), 0.3f, {50, 120, 60});
  }

  void add_parked(const std::string& category, const Vector2d& q, double heading, bool rider = false) {
    Agent a = make_agent(category, Behaviour::Parked, rider);
    a.path = still_path(q, heading);
    a.motion = Motion::still(0.0);
    a.yaw_offset = rng.normal(0.0, 0.03);
    w.agents.push_back(std::move(a));
  }
  // The same, remembering the road position (so the agent can later be turned into a mover).
  void add_parked_at(const std::string& category, const Vector2d& q, double heading, int road, int side, double s, double lateral) {
    add_parked(category, q, heading);
    Agent& a = w.agents.back();
    a.road = road, a.side = side, a.road_s = s, a.road_lateral = lateral;
  }

  void add_parking_lot(const Vector2d& c, double h, double len, double depth, double side_sign) {
    occupy(c, h, len, depth, &w.ground, Ground::ParkingLot);
    const double occ = rng.uniform(P.parking_lot_occupancy_min, P.parking_lot_occupancy_max);
    const Vector2d t = dir(h), n = left_of(h) * side_sign;  // n points away from the road
    for (double row = 3.0; row + 2.5 < depth; row += 5.5) {
      if (static_cast<int>((row - 3.0) / 5.5) % 3 == 2) continue;  // aisle
      for (double u = -len / 2 + 1.5; u + 1.5 < len / 2; u += 2.7) {
        if (!rng.chance(occ)) continue;
        const Vector2d q = c + t * u + n * (row - depth / 2);
        const double heading = h + side_sign * M_PI / 2 + (rng.chance(0.5) ? 0.0 : M_PI);
        static const char* kLotCats[] = {"vehicle.car", "vehicle.truck", "vehicle.trailer"};
        add_parked(kLotCats[rng.pick(P.parking_lot_mix)], q, heading);
      }
    }
  }

  void build_lots() {
    for (std::size_t ri = 0; ri < w.roads.size(); ++ri) {
      const Road& r = w.roads[ri];
      for (int side = 0; side < 2; ++side) {
        const double sign = side == 0 ? -1.0 : 1.0;
        for (double s = rng.uniform(0, 10); s < r.center.length();) {
          const double len = rng.uniform(12, 40);
          const Pose2 p = r.center.at(s + len / 2);
          const Vector2d n = left_of(p.heading) * sign;
          const double setback = rng.uniform(1.0, 8.0), depth = rng.uniform(10, 28);
          const Vector2d c = p.position + n * (r.outer_half(side) + setback + depth / 2);
          const double u = rng.uniform();
          if (u < P.building_prob) {
            if (footprint_free(c, p.heading, len, depth)) add_building(c, p.heading, len, depth);
          } else if (u < P.building_prob + P.parking_lot_prob) {
            if (footprint_free(c, p.heading, len, depth)) add_parking_lot(c, p.heading, len, depth, sign);
          } else if (footprint_free(c, p.heading, len, depth)) {
            occupy(c, p.heading, len, depth);
            if (rng.chance(P.wall_prob)) {  // a wall along the front of the lot
              const Vector2d q = p.position + n * (r.outer_half(side) + setback);
              const double wh = rng.uniform(1.0, 2.6);
              add_static(Primitive::Kind::Cuboid, Vector3d(q.x(), q.y(), wh / 2), p.heading, Vector3d(len / 2, 0.15, wh / 2), 0.2f,
                         {150, 150, 160});
            }
            for (int k = rng.integer(0, 4); k > 0; --k) {  // a few trees or bushes
              const Vector2d q = c + dir(p.heading) * rng.uniform(-len / 2.5, len / 2.5) + n * rng.uniform(-depth / 3, depth / 3);
              if (rng.chance(0.6)) add_tree(q);
              else add_static(Primitive::Kind::Ellipsoid, Vector3d(q.x(), q.y(), 0.6), 0.0, Vector3d(1.2, 1.0, 0.8), 0.25f, {40, 110, 50});
            }
          }
          s += len + rng.uniform(1.0, 9.0);
        }
      }
    }
  }

  // ---- street furniture, parking lanes, roadworks
  void build_street(std::size_t ri) {
    const Road& r = w.roads[ri];
    const double L = r.center.length();
    const double lanes_half = r.lanes_per_direction * r.lane_width;
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? -1.0 : 1.0;
      double blocked_lo = -1, blocked_hi = -1;
      if (rng.chance(P.roadwork_prob / 2)) {  // a roadwork zone on this side
        blocked_lo = rng.uniform(20, std::max(21.0, L - 60));
        blocked_hi = blocked_lo + rng.uniform(15, 45);
        for (double s = blocked_lo; s < blocked_hi; s += 2.4) {
          const Pose2 p = r.center.at(s);
          const Vector2d q = p.position + left_of(p.heading) * sign * (lanes_half + 0.45);
          if (on_other_carriageway(q, ri, 1.0)) continue;
          add_parked("movable_object.barrier", q, p.heading);
          w.agents.back().behaviour = Behaviour::Static;
        }
        for (int k = 0; k < 8; ++k) {  // cone taper in front of the zone
          const Pose2 p = r.center.at(blocked_lo - 3.0 - 2.5 * k);
          const Vector2d q = p.position + left_of(p.heading) * sign * (lanes_half + 0.3 + 0.15 * k);
          add_parked("movable_object.trafficcone", q, p.heading);
          w.agents.back().behaviour = Behaviour::Static;
        }
        for (int k = rng.integer(1, 3); k > 0; --k) {
          const Pose2 p = r.center.at(rng.uniform(blocked_lo, blocked_hi));
          const Vector2d q = p.position + left_of(p.heading) * sign * (lanes_half + 1.3 + rng.uniform(0, 0.8));
          add_parked("human.pedestrian.construction_worker", q, rng.uniform(-M_PI, M_PI));
          w.agents.back().behaviour = Behaviour::Standing;
        }
        if (rng.chance(0.8)) {
          const Pose2 p = r.center.at(0.5 * (blocked_lo + blocked_hi));
          add_parked("vehicle.construction", p.position + left_of(p.heading) * sign * (lanes_half + r.parking[side] + 0.5), p.heading);
        }
      }
      // Parking lane.
      if (r.parking[side] > 0) {
        for (double s = rng.uniform(2, 8); s < L - 3;) {
          static const char* kLaneCats[] = {"vehicle.car", "vehicle.truck", "vehicle.trailer", "vehicle.motorcycle"};
          const std::string cat = kLaneCats[rng.pick(P.parked_mix)];
          const double len = cat == "vehicle.car" ? 4.6 : (cat == "vehicle.truck" ? 6.8 : (cat == "vehicle.trailer" ? 12.0 : 2.1));
          const double gap = rng.uniform(0.6, 3.0);
          const double sc = s + len / 2;
          s += len + gap;
          if (sc > blocked_lo - 8 && sc < blocked_hi + 3) continue;
          const Pose2 p = r.center.at(sc);
          const double lateral = sign * (lanes_half + r.parking[side] / 2 + rng.uniform(-0.15, 0.1));
          const Vector2d q = p.position + left_of(p.heading) * lateral;
          if (on_other_carriageway(q, ri, 2.5)) continue;
          if (!rng.chance(P.parked_occupancy)) continue;
          const double heading = side == 0 ? p.heading : p.heading + M_PI;  // parked in the direction of traffic
          add_parked_at(cat, q, heading, static_cast<int>(ri), side, sc, lateral);
        }
      }
      // Poles and trees at the curb, parked bicycles at the building side of the sidewalk.
      const double curb = r.carriage_half(side);
      for (double s = rng.uniform(0, P.pole_spacing_m); s < L; s += P.pole_spacing_m * rng.uniform(0.8, 1.2)) {
        const Pose2 p = r.center.at(s);
        const Vector2d q = p.position + left_of(p.heading) * sign * (curb + 0.4);
        if (on_other_carriageway(q, ri, 0.5)) continue;
        const double hgt = rng.uniform(4.5, 9.0);
        add_static(Primitive::Kind::Cylinder, Vector3d(q.x(), q.y(), hgt / 2), 0.0, Vector3d(0.12, 0.12, hgt / 2), 0.35f, {110, 110, 110});
      }
      if (rng.chance(P.tree_side_prob)) {
        for (double s = rng.uniform(0, P.tree_spacing_m); s < L; s += P.tree_spacing_m * rng.uniform(0.7, 1.3)) {
          const Pose2 p = r.center.at(s);
          const Vector2d q = p.position + left_of(p.heading) * sign * (curb + 1.0);
          if (on_other_carriageway(q, ri, 2.0)) continue;
          add_tree(q);
        }
      }
      const int groups = static_cast<int>(P.parked_bicycles_per_100m * L / 100 / 2.0 + rng.uniform());
      for (int g = 0; g < groups; ++g) {
        const double s0 = rng.uniform(0, L);
        const int n = rng.integer(1, 4);
        for (int k = 0; k < n; ++k) {
          const Pose2 p = r.center.at(s0 + 0.75 * k);
          const double lateral = sign * (r.outer_half(side) - 0.9);
          const Vector2d q = p.position + left_of(p.heading) * lateral;
          if (on_other_carriageway(q, ri, 1.0)) continue;
          add_parked_at(rng.chance(0.85) ? "vehicle.bicycle" : "vehicle.motorcycle", q, p.heading + M_PI / 2 + rng.normal(0, 0.1),
                        static_cast<int>(ri), side, s0 + 0.75 * k, lateral);
        }
      }
    }
  }

  // ---- traffic
  std::string vehicle_category() {
    static const char* kCats[] = {"vehicle.car", "vehicle.truck", "bus", "vehicle.motorcycle", "tractor", "vehicle.emergency.police"};
    const std::string c = kCats[rng.pick(P.vehicle_mix)];
    if (c == "bus") return rng.chance(0.9) ? "vehicle.bus.rigid" : "vehicle.bus.bendy";
    return c;
  }

  // Fills one lane with a platoon sharing one motion (so its vehicles keep their gaps): shifts are
  // arc-length offsets from the motion's s. `keep_clear` is an interval of shifts left empty (the ego).
  void platoon(const Polyline& lane, const Motion& motion, double lo, double hi, double keep_lo, double keep_hi, int lane_index,
               int lanes) {
    const double mean_gap = 100.0 / std::max(1e-3, P.moving_vehicles_per_100m_lane);
    double prev_half = 0;
    for (double s = lo + rng.uniform(0, mean_gap); s < hi;) {
      const std::string cat = vehicle_category();
      const bool tractor = cat == "tractor";
      Agent a = make_agent(tractor ? "vehicle.truck" : cat, Behaviour::Driving, cat == "vehicle.motorcycle", tractor);
      const double half = a.wlh.y() / 2;
      s += prev_half + half;
      double total_half = half;
      Agent trailer;
      if (tractor) {
        trailer = make_agent("vehicle.trailer", Behaviour::Driving);
        total_half = half + 0.6 + trailer.wlh.y();
      }
      if (s + half > keep_lo && s - total_half < keep_hi) {
        s = keep_hi + total_half + 2.0;
        prev_half = 0;
        continue;
      }
      a.path = lane;
      a.motion = motion;
      a.s_shift = s;
      a.lateral = lane_motion(a, lane, motion, s, lane_index, lanes);
      w.agents.push_back(a);
      if (tractor) {
        trailer.path = lane;
        trailer.motion = motion;
        trailer.lateral = a.lateral;  // the trailer passes where the truck passed
        trailer.s_shift = s - half - 0.6 - trailer.wlh.y() / 2;
        w.agents.push_back(std::move(trailer));
      }
      prev_half = total_half + std::max(2.5, -mean_gap * std::log(1.0 - rng.uniform()));
      s += total_half - half;
    }
  }

  void build_traffic(std::size_t ri) {
    const Road& r = w.roads[ri];
    const double L = r.center.length();
    for (int direction = 0; direction < 2; ++direction) {
      const Polyline base = direction == 0 ? r.center : reversed(r.center);
      for (int lane = 0; lane < r.lanes_per_direction; ++lane) {
        const Polyline path = base.offset(-(lane + 0.5) * r.lane_width);
        const bool ego_lane = ri == 0 && direction == 0 && (path.at(0).position - w.ego_path.at(0).position).norm() < 0.5;
        if (ego_lane) {
          const double e = w.ego_motion.s(0.0);
          platoon(path, w.ego_motion, -e - 20, L - e, -4.8, 4.8, lane, r.lanes_per_direction);
        } else {
          const bool tight = path.min_radius(0, L) < 40;
          SpeedProfile prof = cruise_profile(tight ? 6.0 : 13.0, 0.1, 0.35);
          Motion m = Motion::integrate(0.0, -1.0, duration + 1.0, 0.05, [&prof](double t, double) { return prof(t); });
          platoon(path, m, -30, L + 30, 1, -1, lane, r.lanes_per_direction);
        }
      }
      // Cyclists at the right edge of the carriageway.
      const int cyclists = static_cast<int>(P.cyclists_per_100m * L / 100 / 2 + rng.uniform());
      const Polyline edge = base.offset(-(r.lanes_per_direction * r.lane_width - 0.6));
      for (int k = 0; k < cyclists; ++k) {
        Agent a = make_agent("vehicle.bicycle", Behaviour::Riding, true);
        a.path = edge;
        WalkParams wp = cyclist_walk(rng.uniform(2.5, 6.5));
        wp.band_lo = -0.35, wp.band_hi = 0.35;
        a.trajectory = to_trajectory(edge, random_walk({rng.uniform(0, L), 0.0, 0.0}, edge.length(), -1.0, duration + 1.0, -2.0, wp, rng), -1.0);
        w.agents.push_back(std::move(a));
      }
    }
    // Pedestrians on both sidewalks.
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? -1.0 : 1.0;
      const int n = static_cast<int>(P.pedestrians_per_100m_sidewalk * L / 100 + rng.uniform());
      for (int k = 0; k < n; ++k) {
        const double lateral = sign * (r.carriage_half(side) + r.sidewalk * rng.uniform(0.25, 0.85));
        const double s = rng.uniform(0, L);
        const Pose2 p = r.center.at(s);
        const Vector2d q = p.position + left_of(p.heading) * lateral;
        if (on_other_carriageway(q, ri, 0.5)) continue;
        const double u = rng.uniform();
        const std::string cat = u < 0.05 ? "human.pedestrian.child" : (u < 0.06 ? "human.pedestrian.police_officer" : "human.pedestrian.adult");
        if (rng.chance(P.pedestrian_walking_share)) {
          const bool back = rng.chance(0.5);
          const int companions = rng.chance(M.pedestrian_group_prob) ? rng.integer(1, 2) : 0;
          add_walkers(cat, static_cast<int>(ri), side, back, s, lateral, 0.0, -2.0, companions);
        } else {
          const int group = rng.chance(0.3) ? rng.integer(2, 3) : 1;
          for (int g = 0; g < group; ++g) {
            add_parked_at(g == 0 ? cat : "human.pedestrian.adult", q + dir(p.heading) * (0.8 * g), rng.uniform(-M_PI, M_PI),
                          static_cast<int>(ri), side, s + 0.8 * g, lateral);
            w.agents.back().behaviour = Behaviour::Standing;
          }
        }
      }
    }
  }

  void build_crossers() {
    for (const auto& [pose, len] : crosswalks) {
      const int n = rng.integer(0, P.crossing_pedestrians_max);
      for (int k = 0; k < n; ++k) {
        Agent a = make_agent("human.pedestrian.adult", Behaviour::Walking);
        const double side = rng.chance(0.5) ? 1.0 : -1.0;
        const Vector2d across = left_of(pose.heading) * side;
        const Vector2d start = pose.position - across * (len / 2) + dir(pose.heading) * rng.uniform(-1.2, 1.2);
        a.path = straight_line(start, std::atan2(across.y(), across.x()), len);
        WalkParams wp = pedestrian_walk();
        wp.band_lo = -1.0, wp.band_hi = 1.0;
        wp.pause_rate = 0.0;
        wp.stop_at_end = true;
        const double t_go = rng.uniform(-5.0, duration);
        a.trajectory = to_trajectory(a.path, random_walk({0.0, 0.0, 0.0}, len, -1.0, duration + 1.0, t_go, wp, rng), -1.0);
        w.agents.push_back(std::move(a));
      }
    }
  }

  // ---- random walks (agent_motion.hpp) and moving shares
  WalkParams pedestrian_walk() {
    WalkParams wp;
    wp.preferred_speed = rng.uniform(0.9, 1.6);
    wp.speed_sd = M.pedestrian_speed_sd_mps;
    wp.max_speed = 0.9 * M.pedestrian_max_speed_mps;
    wp.max_accel = 0.7 * M.pedestrian_max_accel_mps2;
    wp.max_turn_rate = 0.8 * M.pedestrian_max_turn_rate_dps * M_PI / 180.0;
    wp.heading_sd = M.pedestrian_heading_sd_dps * M_PI / 180.0;
    wp.pause_rate = M.pedestrian_pause_rate_hz;
    wp.turn_back_rate = M.pedestrian_turn_back_rate_hz;
    return wp;
  }
  WalkParams cyclist_walk(double speed) {
    WalkParams wp;
    wp.preferred_speed = std::min(speed, 0.9 * M.cycle_max_speed_mps);
    wp.speed_sd = 0.4;
    wp.max_speed = 0.95 * M.cycle_max_speed_mps;
    wp.max_accel = 0.5 * M.vehicle_max_accel_mps2;
    wp.max_turn_rate = 1.0;
    wp.max_curvature = 0.8 / 3.0;  // turning radius >= 3.75 m
    wp.heading_sd = 0.08;
    return wp;
  }

  // Walkers on a sidewalk of road ri: the leader and its companions (a group walks side by side).
  // `lateral` is the offset from the road centre (left positive), `phi` the heading relative to the
  // walking direction's path, t_go when they set off.
  void add_walkers(const std::string& category, int ri, int side, bool back, double s, double lateral, double phi, double t_go,
                   int companions) {
    const Road& r = w.roads[static_cast<std::size_t>(ri)];
    const double sign = side == 0 ? -1.0 : 1.0;
    double lo = sign * (r.carriage_half(side) + 0.4), hi = sign * (r.outer_half(side) - 0.4);
    if (back) lo = -lo, hi = -hi;
    const double mid = 0.5 * (lo + hi);  // the walk runs along the sidewalk's centre line
    const Polyline base = (back ? reversed(r.center) : r.center).offset(mid);
    const double fs = back ? r.center.length() - s : s, fl = (back ? -lateral : lateral) - mid;
    WalkParams wp = pedestrian_walk();
    wp.band_lo = std::min(lo, hi) - mid, wp.band_hi = std::max(lo, hi) - mid;
    const auto walk = random_walk({fs, fl, phi}, base.length(), -1.0, duration + 1.0, t_go, wp, rng);
    const double towards_middle = fl < 0.5 * (wp.band_lo + wp.band_hi) ? 1.0 : -1.0;
    for (int g = 0; g <= companions; ++g) {
      Agent a = make_agent(g == 0 ? category : "human.pedestrian.adult", Behaviour::Walking);
      a.path = base;
      a.trajectory = to_trajectory(base, walk, -1.0, towards_middle * 0.75 * g);
      w.agents.push_back(std::move(a));
    }
  }

  static int share_class(const std::string& c) {
    if (c == "vehicle.car" || c.rfind("vehicle.emergency", 0) == 0) return 0;
    if (c == "vehicle.truck") return 1;
    if (c == "vehicle.motorcycle") return 2;
    if (c == "vehicle.bicycle") return 3;
    if (c == "human.pedestrian.adult" || c == "human.pedestrian.child" || c == "human.pedestrian.police_officer") return 4;
    return -1;
  }

  // A vehicle parked in a parking lane pulls out into the rightmost lane at a random time and drives off.
  void pull_out(Agent& a) {
    const Road& r = w.roads[static_cast<std::size_t>(a.road)];
    const bool back = a.side == 1;
    const Polyline lane = (back ? reversed(r.center) : r.center).offset(-(r.lanes_per_direction - 0.5) * r.lane_width);
    const double s_lane = back ? r.center.length() - a.road_s : a.road_s;
    const double d0 = (back ? -a.road_lateral : a.road_lateral) + (r.lanes_per_direction - 0.5) * r.lane_width;
    const double t_go = rng.uniform(0.0, 0.7 * duration), v = rng.uniform(4.0, 9.0);
    SpeedProfile prof;
    prof.knots = {{t_go, 0.0}};
    cruise_knots(prof, t_go + v / 1.2, v, duration + 1.0, 11.0);
    a.path = lane;
    a.motion = Motion::integrate(s_lane, -1.0, duration + 1.0, 0.05, [&prof](double t, double) { return prof(t); });
    a.s_shift = 0.0;
    a.yaw_offset = 0.0;
    a.lateral = LateralProfile();
    a.lateral.add_offset(d0);
    a.lateral.add_step(s_lane + 0.5, rng.uniform(12.0, 18.0), -d0);
    a.behaviour = Behaviour::Driving;
    a.road = -1;
  }

  // The path an agent on a sidewalk sets off along: the sidewalk's centre line, in a random
  // direction, with the agent's position on it and the walkable band (margin from both edges).
  struct SidewalkPath {
    Polyline base;
    double s = 0.0, l = 0.0;            ///< the agent's arc length and lateral offset on `base`
    double band_lo = 0.0, band_hi = 0.0;  ///< walkable lateral band around `base`
  };
  SidewalkPath sidewalk_path(const Agent& a, double margin_m) {
    const Road& r = w.roads[static_cast<std::size_t>(a.road)];
    const bool back = rng.chance(0.5);
    const double sign = (a.side == 0 ? -1.0 : 1.0) * (back ? -1.0 : 1.0);
    const double lo = sign * (r.carriage_half(a.side) + margin_m), hi = sign * (r.outer_half(a.side) - margin_m), mid = 0.5 * (lo + hi);
    SidewalkPath p;
    p.base = (back ? reversed(r.center) : r.center).offset(mid);
    p.s = back ? r.center.length() - a.road_s : a.road_s;
    p.l = (back ? -a.road_lateral : a.road_lateral) - mid;
    p.band_lo = std::min(lo, hi) - mid, p.band_hi = std::max(lo, hi) - mid;
    return p;
  }

  // A parked bicycle / motorcycle is mounted and ridden off along the sidewalk.
  void ride_off(Agent& a) {
    const SidewalkPath p = sidewalk_path(a, 0.5);
    WalkParams wp = cyclist_walk(rng.uniform(2.0, 4.0));
    if (a.category == "vehicle.motorcycle") wp.max_curvature = 0.8 / M.vehicle_min_turn_radius_m;  // a vehicle's turning radius
    wp.band_lo = p.band_lo, wp.band_hi = p.band_hi;
    const double phi = wrap_angle(a.box_at(0.0).yaw() - p.base.at(p.s).heading);
    a.trajectory = to_trajectory(p.base, random_walk({p.s, p.l, phi}, p.base.length(), -1.0, duration + 1.0, rng.uniform(0.0, 0.7 * duration), wp, rng), -1.0);
    a.with_rider = true;
    if (a.category == "vehicle.bicycle") a.wlh.z() = std::max(a.wlh.z() * 1.3, 1.5);
    a.parts = agent_parts(a.category, a.wlh, true, rng);
    a.yaw_offset = 0.0;
    a.behaviour = Behaviour::Riding;
    a.road = -1;
  }

  // Moving shares (MotionParams): parked / standing agents become movers, or walkers stop, until
  // each class has its share of movers (as far as convertible agents exist).
  void balance_moving_shares() {
    const double target[5] = {M.car_moving_share, M.truck_moving_share, M.motorcycle_moving_share, M.bicycle_moving_share,
                              M.pedestrian_moving_share};
    for (int c = 0; c < 5; ++c) {
      std::vector<std::size_t> movers, convertible;
      long statics = 0;
      for (std::size_t i = 0; i < w.agents.size(); ++i) {
        const Agent& a = w.agents[i];
        if (share_class(a.category) != c) continue;
        if (a.moving_behaviour()) {
          movers.push_back(i);
        } else {
          ++statics;
          if (a.road >= 0 && (a.behaviour == Behaviour::Parked || a.behaviour == Behaviour::Standing)) convertible.push_back(i);
        }
      }
      const long total = static_cast<long>(movers.size()) + statics;
      const long want = std::lround(target[c] * static_cast<double>(total));
      auto shuffle = [&](std::vector<std::size_t>& v) {
        for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[static_cast<std::size_t>(rng.integer(0, static_cast<int>(i) - 1))]);
      };
      if (want > static_cast<long>(movers.size())) {
        shuffle(convertible);
        const auto n = std::min<std::size_t>(convertible.size(), static_cast<std::size_t>(want - static_cast<long>(movers.size())));
        for (std::size_t k = 0; k < n; ++k) {
          Agent& a = w.agents[convertible[k]];
          if (c == 4) {
            start_walking(a);
          } else if (c == 3 || c == 2) {
            if (a.road_lateral != 0.0 && std::abs(a.road_lateral) > w.roads[static_cast<std::size_t>(a.road)].carriage_half(a.side)) ride_off(a);
            else pull_out(a);
          } else {
            pull_out(a);
          }
        }
      } else if (c == 4 && want < static_cast<long>(movers.size())) {
        std::vector<std::size_t> walkers;
        for (std::size_t i : movers)
          if (!w.agents[i].trajectory.empty()) walkers.push_back(i);
        shuffle(walkers);
        const auto n = std::min<std::size_t>(walkers.size(), static_cast<std::size_t>(static_cast<long>(movers.size()) - want));
        for (std::size_t k = 0; k < n; ++k) {
          Agent& a = w.agents[walkers[k]];
          a.trajectory = Trajectory(0.0, 0.1, {a.trajectory.at(0.0)});
          a.behaviour = Behaviour::Standing;
        }
      }
    }
  }

  // A standing pedestrian sets off along its sidewalk (its companions in a standing group stay).
  void start_walking(Agent& a) {
    const SidewalkPath p = sidewalk_path(a, 0.4);
    WalkParams wp = pedestrian_walk();
    wp.band_lo = p.band_lo, wp.band_hi = p.band_hi;
    const double phi = wrap_angle(a.box_at(0.0).yaw() - p.base.at(p.s).heading);
    a.trajectory = to_trajectory(p.base, random_walk({p.s, p.l, phi}, p.base.length(), -1.0, duration + 1.0, rng.uniform(-5.0, 0.7 * duration), wp, rng), -1.0);
    a.yaw_offset = 0.0;
    a.behaviour = Behaviour::Walking;
    a.road = -1;
  }

  SceneWorld build() {
    build_roads();
    paint_ground();
    build_lots();
    for (std::size_t ri = 0; ri < w.roads.size(); ++ri) build_street(ri);
    for (std::size_t ri = 0; ri < w.roads.size(); ++ri) build_traffic(ri);
    build_crossers();
    balance_moving_shares();
    return std::move(w);
  }
};

}  // namespace

SceneWorld build_scene_world(const WorldParams& params, std::uint64_t seed, double duration_s, const MotionParams& motion) {
  return Builder(params, motion, seed, duration_s).build();
}

}  // namespace sot::synth

// Category-specific shapes of the agents: a car is a body, a cabin and wheels; a pedestrian legs,
// torso, arms and head; a bicycle thin wheels, a frame and possibly a rider; and so on. All parts
// stay inside the annotation box (the box is the tight cuboid around them, as in nuScenes).
#include <cmath>

#include "datasets/nuscenes/protocol_data.hpp"
#include "datasets/synth/random.hpp"
#include "datasets/synth/world.hpp"

namespace sot::synth {
namespace {

using Eigen::Vector3d;
using Kind = Primitive::Kind;

struct Colour {
  std::uint8_t b, g, r;
};

Primitive part(Kind kind, const Vector3d& centre, const Vector3d& half, float refl, Colour c) {
  Primitive p;
  p.kind = kind;
  p.pose = Transform::Identity();
  p.pose.translation() = centre;
  p.half_extents = half;
  p.reflectivity = refl;
  p.color[0] = c.b, p.color[1] = c.g, p.color[2] = c.r;
  return p;
}

// A wheel: a cylinder whose axis lies along the box's y.
Primitive wheel(const Vector3d& centre, double radius, double half_width) {
  Primitive p = part(Kind::Cylinder, centre, Vector3d(radius, radius, half_width), 0.04f, {25, 25, 25});
  p.pose.linear() = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitX()).toRotationMatrix();
  return p;
}

Colour paint(Rng& rng) {
  static const Colour kPaints[] = {{235, 235, 235}, {30, 30, 30}, {160, 160, 160}, {110, 110, 115}, {40, 40, 150},
                                   {140, 70, 30},   {60, 110, 60}, {200, 200, 190}, {20, 120, 200}, {90, 60, 40}};
  return kPaints[rng.integer(0, 9)];
}

// Paint reflectivity: light paints return more.
float paint_reflectivity(Colour c) { return 0.06f + 0.22f * static_cast<float>(c.r + c.g + c.b) / (3.0f * 255.0f); }

void add_person(std::vector<Primitive>& out, double base_z, double height, double width, double x, Colour shirt,
                bool seated) {
  // Proportions of a standing adult; a seated rider has shorter visible legs.
  const double leg = seated ? 0.0 : 0.47 * height;
  const double torso_h = 0.32 * height, head_r = std::min(0.11, 0.065 * height);
  const double torso_z = base_z + leg + 0.5 * torso_h;
  const Colour skin{120, 150, 200}, trousers{60, 45, 40};
  if (!seated) {
    for (double y : {-0.09, 0.09})
      out.push_back(part(Kind::Cylinder, Vector3d(x, y * width / 0.6, base_z + 0.5 * leg), Vector3d(0.07, 0.07, 0.5 * leg),
                         0.10f, trousers));
  }
  out.push_back(part(Kind::Ellipsoid, Vector3d(x, 0, torso_z), Vector3d(0.13, std::min(0.2, 0.33 * width), 0.55 * torso_h),
                     0.14f, shirt));
  for (double y : {-1.0, 1.0})
    out.push_back(part(Kind::Cylinder, Vector3d(x, y * std::min(0.25, 0.42 * width), torso_z - 0.05 * height),
                       Vector3d(0.045, 0.045, 0.16 * height), 0.12f, shirt));
  out.push_back(part(Kind::Ellipsoid, Vector3d(x, 0, torso_z + 0.5 * torso_h + 0.9 * head_r + 0.02),
                     Vector3d(head_r * 0.9, head_r * 0.8, head_r), 0.12f, skin));
}

std::vector<Primitive> car(const Vector3d& wlh, Rng& rng, bool police) {
  const double w = wlh.x(), l = wlh.y(), h = wlh.z();
  const Colour c = police ? Colour{200, 200, 200} : paint(rng);
  const float refl = paint_reflectivity(c);
  const double z0 = -h / 2, r = std::min(0.34, 0.2 * h);
  std::vector<Primitive> p;
  const double body_lo = z0 + 0.6 * r, body_hi = z0 + 0.58 * h;
  p.push_back(part(Kind::Cuboid, Vector3d(0, 0, 0.5 * (body_lo + body_hi)), Vector3d(l / 2, w / 2, 0.5 * (body_hi - body_lo)), refl, c));
  p.push_back(part(Kind::Cuboid, Vector3d(-0.06 * l, 0, 0.5 * (body_hi + h / 2)), Vector3d(0.27 * l, 0.44 * w, 0.5 * (h / 2 - body_hi)),
                   0.6f * refl, {70, 60, 50}));
  for (double x : {-0.31 * l, 0.31 * l})
    for (double y : {-1.0, 1.0}) p.push_back(wheel(Vector3d(x, y * (w / 2 - 0.12), z0 + r), r, 0.11));
  if (police) p.push_back(part(Kind::Cuboid, Vector3d(-0.06 * l, 0, h / 2 - 0.04), Vector3d(0.1, 0.3 * w, 0.04), 0.9f, {200, 40, 40}));
  return p;
}

std::vector<Primitive> truck(const Vector3d& wlh, Rng& rng, bool tractor_only) {
  const double w = wlh.x(), l = wlh.y(), h = wlh.z();
  const Colour c = paint(rng);
  const double z0 = -h / 2, r = 0.48;
  std::vector<Primitive> p;
  const double cab_l = tractor_only ? 0.45 * l : 0.26 * l;
  p.push_back(part(Kind::Cuboid, Vector3d(l / 2 - cab_l / 2, 0, z0 + 0.5 * (0.55 + 0.85 * h)),
                   Vector3d(cab_l / 2, w / 2, 0.5 * (0.85 * h - 0.55)), paint_reflectivity(c), c));
  if (!tractor_only) {
    const double box_l = l - cab_l - 0.25;
    p.push_back(part(Kind::Cuboid, Vector3d(-l / 2 + box_l / 2, 0, z0 + 0.5 * (1.0 + h)), Vector3d(box_l / 2, w / 2, 0.5 * (h - 1.0)),
                     0.25f, {215, 215, 215}));
  } else {
    p.push_back(part(Kind::Cuboid, Vector3d(-0.2 * l, 0, z0 + 1.0), Vector3d(0.3 * l, 0.4 * w, 0.15), 0.08f, {40, 40, 40}));
  }
  for (double x : {0.32 * l, -0.22 * l, -0.38 * l})
    for (double y : {-1.0, 1.0}) p.push_back(wheel(Vector3d(x, y * (w / 2 - 0.2), z0 + r), r, 0.2));
  return p;
}

std::vector<Primitive> bus(const Vector3d& wlh, Rng& rng) {
  const double w = wlh.x(), l = wlh.y(), h = wlh.z();
  const Colour c = rng.chance(0.5) ? Colour{40, 90, 200} : Colour{200, 160, 40};
  const double z0 = -h / 2, r = 0.5;
  std::vector<Primitive> p;
  p.push_back(part(Kind::Cuboid, Vector3d(0, 0, z0 + 0.5 * (0.45 + h)), Vector3d(l / 2, w / 2, 0.5 * (h - 0.45)), paint_reflectivity(c), c));
  p.push_back(part(Kind::Cuboid, Vector3d(0, 0, z0 + 0.62 * h), Vector3d(0.47 * l, w / 2 + 0.005, 0.14 * h), 0.05f, {60, 50, 40}));
  for (double x : {0.3 * l, -0.3 * l})
    for (double y : {-1.0, 1.0}) p.push_back(wheel(Vector3d(x, y * (w / 2 - 0.25), z0 + r), r, 0.22));
  return p;
}

std::vector<Primitive> trailer(const Vector3d& wlh, Rng& rng) {
  const double w = wlh.x(), l = wlh.y(), h = wlh.z();
  const Colour c = rng.chance(0.6) ? Colour{225, 225, 225} : paint(rng);
  const double z0 = -h / 2, r = 0.48;
  std::vector<Primitive> p;
  p.push_back(part(Kind::Cuboid, Vector3d(0.02 * l, 0, z0 + 0.5 * (1.15 + h)), Vector3d(0.48 * l, w / 2, 0.5 * (h - 1.15)), 0.25f, c));
  for (double x : {-0.3 * l, -0.4 * l})
    for (double y : {-1.0, 1.0}) p.push_back(wheel(Vector3d(x, y * (w / 2 - 0.25), z0 + r), r, 0.22));
  p.push_back(part(Kind::Cuboid, Vector3d(0.3 * l, 0, z0 + 0.55), Vector3d(0.08, 0.6 * w / 2, 0.55), 0.1f, {50, 50, 50}));
  return p;
}

std::vector<Primitive> cycle(const Vector3d& wlh, Rng& rng, bool motor, bool rider) {
  const double w = wlh.x(), l = wlh.y(), h = wlh.z();
  const double z0 = -h / 2;
  const double r = std::min(motor ? 0.32 : 0.34, 0.22 * l);
  const Colour c = paint(rng);
  std::vector<Primitive> p;
  for (double x : {-(l / 2 - r), l / 2 - r}) p.push_back(wheel(Vector3d(x, 0, z0 + r), r, motor ? 0.06 : 0.02));
  if (motor) {
    p.push_back(part(Kind::Cuboid, Vector3d(0, 0, z0 + r + 0.12), Vector3d(0.28 * l, 0.18, 0.2), paint_reflectivity(c), c));
  } else {
    p.push_back(part(Kind::Cuboid, Vector3d(0, 0, z0 + r + 0.08), Vector3d(0.3 * l, 0.02, 0.03), 0.2f, c));
    p.push_back(part(Kind::Cuboid, Vector3d(-0.08 * l, 0, z0 + r + 0.22), Vector3d(0.02, 0.02, 0.2), 0.2f, c));
    p.push_back(part(Kind::Cuboid, Vector3d(0.28 * l, 0, z0 + r + 0.3), Vector3d(0.02, std::min(0.25, w / 2), 0.02), 0.2f, c));
  }
  if (rider) {
    const double seat = z0 + r + (motor ? 0.35 : 0.45);
    add_person(p, seat, std::max(0.3, h / 2 - seat) / 0.58, std::min(w, 0.6), -0.05 * l, paint(rng), true);
    for (double y : {-0.12, 0.12})  // legs down to the pedals
      p.push_back(part(Kind::Cylinder, Vector3d(0.02 * l, y, 0.5 * (seat + z0 + r)), Vector3d(0.06, 0.06, 0.5 * (seat - z0 - r)), 0.1f,
                       {60, 45, 40}));
  }
  return p;
}

std::vector<Primitive> pedestrian(const Vector3d& wlh, Rng& rng, const std::string& category) {
  std::vector<Primitive> p;
  Colour shirt = paint(rng);
  if (category == "human.pedestrian.construction_worker") shirt = {40, 200, 250};
  if (category == "human.pedestrian.police_officer") shirt = {90, 40, 20};
  add_person(p, -wlh.z() / 2, wlh.z(), wlh.x(), 0.0, shirt, false);
  return p;
}

}  // namespace

std::vector<Primitive> agent_parts(const std::string& category, const Eigen::Vector3d& wlh, bool with_rider, Rng& rng) {
  if (category == "vehicle.car") return car(wlh, rng, false);
  if (category == "vehicle.emergency.police" || category == "vehicle.emergency.ambulance") return car(wlh, rng, true);
  if (category == "vehicle.truck") return truck(wlh, rng, with_rider);  // with_rider marks a tractor unit here
  if (category == "vehicle.construction") return truck(wlh, rng, false);
  if (category == "vehicle.bus.rigid" || category == "vehicle.bus.bendy") return bus(wlh, rng);
  if (category == "vehicle.trailer") return trailer(wlh, rng);
  if (category == "vehicle.bicycle") return cycle(wlh, rng, false, with_rider);
  if (category == "vehicle.motorcycle") return cycle(wlh, rng, true, with_rider);
  if (category.rfind("human.pedestrian", 0) == 0) return pedestrian(wlh, rng, category);
  if (category == "movable_object.trafficcone") {
    return {part(Kind::Cylinder, Eigen::Vector3d(0, 0, 0.05), Eigen::Vector3d(0.12, 0.12, wlh.z() / 2 - 0.05), 0.6f, {20, 100, 240}),
            part(Kind::Cuboid, Eigen::Vector3d(0, 0, -wlh.z() / 2 + 0.025), Eigen::Vector3d(wlh.y() / 2, wlh.x() / 2, 0.025), 0.1f,
                 {30, 30, 30})};
  }
  if (category == "movable_object.barrier") {
    const double h = wlh.z();
    return {part(Kind::Cuboid, Eigen::Vector3d(0, 0, 0.15 * h), Eigen::Vector3d(wlh.y() / 2, wlh.x() / 2 * 0.6, 0.35 * h), 0.5f,
                 {240, 240, 240}),
            part(Kind::Cuboid, Eigen::Vector3d(0, 0, -0.35 * h), Eigen::Vector3d(wlh.y() / 2 * 0.95, wlh.x() / 2, 0.15 * h), 0.3f,
                 {30, 60, 220})};
  }
  // Anything else: a plain block.
  return {part(Kind::Cuboid, Eigen::Vector3d::Zero(), Eigen::Vector3d(wlh.y() / 2, wlh.x() / 2, wlh.z() / 2), 0.2f, {128, 128, 128})};
}

std::string segmentor_class_of(const std::string& category) { return nuscenes::taxonomy().segmentor_class(category); }

}  // namespace sot::synth

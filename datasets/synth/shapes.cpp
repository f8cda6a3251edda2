#include "datasets/synth/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sot::synth {
namespace {

// Slab test of a centred box with half extents h; returns the entry t > t_min (or the exit t when
// the origin lies inside), negative on a miss.
double intersect_cuboid(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& h, double t_min) {
  double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (std::abs(o[a]) > h[a]) return -1.0;
      continue;
    }
    const double inv = 1.0 / d[a];
    double ta = (-h[a] - o[a]) * inv, tb = (h[a] - o[a]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return -1.0;
  }
  if (t0 > t_min) return t0;
  if (t1 > t_min) return t1;
  return -1.0;
}

// Finite cylinder along z (radius r, half height hz) with its two caps.
double intersect_cylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r, double hz, double t_min) {
  double best = std::numeric_limits<double>::infinity();
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-14) {
    const double b = o.x() * d.x() + o.y() * d.y();
    const double c = o.x() * o.x() + o.y() * o.y() - r * r;
    const double disc = b * b - a * c;
    if (disc >= 0.0) {
      const double sq = std::sqrt(disc);
      for (double t : {(-b - sq) / a, (-b + sq) / a}) {
        if (t > t_min && t < best && std::abs(o.z() + t * d.z()) <= hz) best = t;
      }
    }
  }
  if (std::abs(d.z()) > 1e-12) {
    for (double zc : {-hz, hz}) {
      const double t = (zc - o.z()) / d.z();
      if (t > t_min && t < best) {
        const double x = o.x() + t * d.x(), y = o.y() + t * d.y();
        if (x * x + y * y <= r * r) best = t;
      }
    }
  }
  return std::isfinite(best) ? best : -1.0;
}

// Ellipsoid with semi-axes h: scaled to the unit sphere (t is preserved by the scaling).
double intersect_ellipsoid(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& h, double t_min) {
  const Eigen::Vector3d os = o.cwiseQuotient(h), ds = d.cwiseQuotient(h);
  const double a = ds.squaredNorm(), b = os.dot(ds), c = os.squaredNorm() - 1.0;
  const double disc = b * b - a * c;
  if (disc < 0.0) return -1.0;
  const double sq = std::sqrt(disc);
  const double t0 = (-b - sq) / a, t1 = (-b + sq) / a;
  if (t0 > t_min) return t0;
  if (t1 > t_min) return t1;
  return -1.0;
}

}  // namespace

double intersect_local(Primitive::Kind kind, const Eigen::Vector3d& half_extents, const Eigen::Vector3d& o,
                       const Eigen::Vector3d& d, double t_min) {
  switch (kind) {
    case Primitive::Kind::Cuboid: return intersect_cuboid(o, d, half_extents, t_min);
    case Primitive::Kind::Cylinder: return intersect_cylinder(o, d, half_extents.x(), half_extents.z(), t_min);
    case Primitive::Kind::Ellipsoid: return intersect_ellipsoid(o, d, half_extents, t_min);
  }
  return -1.0;
}

double intersect(const Primitive& p, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min) {
  const Eigen::Matrix3d rt = p.pose.linear().transpose();
  const Eigen::Vector3d o = rt * (origin - p.pose.translation());
  const Eigen::Vector3d d = rt * direction;
  return intersect_local(p.kind, p.half_extents, o, d, t_min);
}

double bounding_radius(const Primitive& p) {
  const Eigen::Vector3d& h = p.half_extents;
  switch (p.kind) {
    case Primitive::Kind::Cuboid: return h.norm();
    case Primitive::Kind::Cylinder: return std::sqrt(h.x() * h.x() + h.z() * h.z());
    case Primitive::Kind::Ellipsoid: return h.maxCoeff();
  }
  return h.norm();
}

Eigen::Vector3d outward_normal(const Primitive& p, const Eigen::Vector3d& point) {
  const Eigen::Matrix3d& r = p.pose.linear();
  const Eigen::Vector3d q = r.transpose() * (point - p.pose.translation());
  const Eigen::Vector3d& h = p.half_extents;
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  switch (p.kind) {
    case Primitive::Kind::Cuboid: {
      int axis = 0;
      double best = -1.0;
      for (int a = 0; a < 3; ++a) {
        const double v = std::abs(q[a]) / std::max(h[a], 1e-9);
        if (v > best) best = v, axis = a;
      }
      n[axis] = q[axis] >= 0 ? 1.0 : -1.0;
      break;
    }
    case Primitive::Kind::Cylinder: {
      const double radial = std::hypot(q.x(), q.y()) / std::max(h.x(), 1e-9);
      const double axial = std::abs(q.z()) / std::max(h.z(), 1e-9);
      if (axial > radial) n.z() = q.z() >= 0 ? 1.0 : -1.0;
      else n = Eigen::Vector3d(q.x(), q.y(), 0.0);
      break;
    }
    case Primitive::Kind::Ellipsoid: n = q.cwiseQuotient(h.cwiseProduct(h)); break;
  }
  const double len = n.norm();
  return len > 0 ? Eigen::Vector3d(r * (n / len)) : Eigen::Vector3d::UnitZ();
}

}  // namespace sot::synth

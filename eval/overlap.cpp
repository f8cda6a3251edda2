#include "eval/overlap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

// Without this, Boost.Geometry 1.74 rescales coordinates to an integer grid for robustness, which
// costs about 1e-7 relative accuracy on the intersection area.
#define BOOST_GEOMETRY_NO_ROBUSTNESS
#include <boost/container/static_vector.hpp>
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/ring.hpp>

#include "src/core/error.hpp"

namespace sot::eval {

OverlapMode parse_overlap_mode(std::string_view text) {
  if (text == "reference") return OverlapMode::reference;
  if (text == "centred" || text == "centered") return OverlapMode::centred;
  if (text == "bev") return OverlapMode::bev;
  throw std::invalid_argument("unknown overlap mode '" + std::string(text) + "' (reference, centred, bev)");
}

std::string_view to_string(OverlapMode mode) {
  switch (mode) {
    case OverlapMode::reference: return "reference";
    case OverlapMode::centred: return "centred";
    case OverlapMode::bev: return "bev";
  }
  return "?";
}

ErrorMode parse_error_mode(std::string_view text) {
  if (text == "3d") return ErrorMode::center3d;
  if (text == "bev") return ErrorMode::center_bev;
  throw std::invalid_argument("unknown error mode '" + std::string(text) + "' (3d, bev)");
}

std::string_view to_string(ErrorMode mode) { return mode == ErrorMode::center3d ? "3d" : "bev"; }

std::string describe(OverlapMode mode) {
  switch (mode) {
    case OverlapMode::reference:
      return "reference: 3D IoU = BEV footprint intersection x vertical overlap of [cz-h, cz] / union volume "
             "(the Open3DSOT/P2P evaluation code)";
    case OverlapMode::centred:
      return "centred: 3D IoU = BEV footprint intersection x vertical overlap of [cz-h/2, cz+h/2] / union volume";
    case OverlapMode::bev: return "bev: BEV footprint IoU (intersection area / union area)";
  }
  return "?";
}

std::string describe(ErrorMode mode) {
  return mode == ErrorMode::center3d ? "3d: Euclidean distance between the box centres [m]"
                                     : "bev: distance between the box centres in the xy plane [m]";
}

PreparedBox PreparedBox::from(const Box& box) {
  PreparedBox p;
  p.cx = box.center.x();
  p.cy = box.center.y();
  p.cz = box.center.z();
  p.w = box.width();
  p.l = box.length();
  p.h = box.height();
  const double yaw = box.yaw();
  p.cos_yaw = std::cos(yaw);
  p.sin_yaw = std::sin(yaw);
  p.radius = 0.5 * std::sqrt(p.w * p.w + p.l * p.l);
  // Box::bev_footprint order: (+l/2,+w/2), (-l/2,+w/2), (-l/2,-w/2), (+l/2,-w/2): counter-clockwise.
  const double xs[4] = {0.5 * p.l, -0.5 * p.l, -0.5 * p.l, 0.5 * p.l};
  const double ys[4] = {0.5 * p.w, 0.5 * p.w, -0.5 * p.w, -0.5 * p.w};
  for (int i = 0; i < 4; ++i) {
    p.corners[i][0] = p.cx + p.cos_yaw * xs[i] - p.sin_yaw * ys[i];
    p.corners[i][1] = p.cy + p.sin_yaw * xs[i] + p.cos_yaw * ys[i];
  }
  return p;
}

namespace {

bool circles_apart(const PreparedBox& a, const PreparedBox& b) {
  const double dx = a.cx - b.cx, dy = a.cy - b.cy, r = a.radius + b.radius;
  return dx * dx + dy * dy > r * r;
}

bool identical(const PreparedBox& a, const PreparedBox& b) {
  return a.cx == b.cx && a.cy == b.cy && a.cz == b.cz && a.w == b.w && a.l == b.l && a.h == b.h &&
         a.cos_yaw == b.cos_yaw && a.sin_yaw == b.sin_yaw;
}

// A convex polygon of at most 4 + 4 vertices (a rectangle clipped by 4 half-planes), in
// coordinates relative to the first box's centre (keeps the arithmetic away from 1e3 m offsets).
struct SmallPolygon {
  double x[12], y[12];
  int n = 0;
};

}  // namespace

double bev_intersection_area(const PreparedBox& a, const PreparedBox& b) {
  if (circles_apart(a, b)) return 0.0;
  SmallPolygon poly, next;
  for (int i = 0; i < 4; ++i) {
    poly.x[i] = a.corners[i][0] - a.cx;
    poly.y[i] = a.corners[i][1] - a.cy;
  }
  poly.n = 4;
  // Sutherland-Hodgman: keep the part of `poly` left of each counter-clockwise edge of b.
  for (int e = 0; e < 4 && poly.n > 0; ++e) {
    const double ex0 = b.corners[e][0] - a.cx, ey0 = b.corners[e][1] - a.cy;
    const double ex1 = b.corners[(e + 1) % 4][0] - a.cx, ey1 = b.corners[(e + 1) % 4][1] - a.cy;
    const double dx = ex1 - ex0, dy = ey1 - ey0;
    next.n = 0;
    double sx = poly.x[poly.n - 1], sy = poly.y[poly.n - 1];
    double ds = dx * (sy - ey0) - dy * (sx - ex0);
    for (int i = 0; i < poly.n; ++i) {
      const double px = poly.x[i], py = poly.y[i];
      const double dp = dx * (py - ey0) - dy * (px - ex0);
      if ((ds >= 0) != (dp >= 0)) {  // the segment s -> p crosses the edge line
        const double t = ds / (ds - dp);
        next.x[next.n] = sx + t * (px - sx);
        next.y[next.n] = sy + t * (py - sy);
        ++next.n;
      }
      if (dp >= 0) {
        next.x[next.n] = px;
        next.y[next.n] = py;
        ++next.n;
      }
      sx = px;
      sy = py;
      ds = dp;
    }
    poly = next;
  }
  if (poly.n < 3) return 0.0;
  double twice = 0.0;  // shoelace
  for (int i = 0, j = poly.n - 1; i < poly.n; j = i++) twice += poly.x[j] * poly.y[i] - poly.x[i] * poly.y[j];
  const double area = 0.5 * twice;
  return std::clamp(area, 0.0, std::min(a.area(), b.area()));
}

namespace {
namespace bg = boost::geometry;
using BgPoint = bg::model::d2::point_xy<double>;
template <typename T, typename Alloc>
using StaticPoints = boost::container::static_vector<T, 16>;
using BgRing = bg::model::ring<BgPoint, /*ClockWise=*/false, /*Closed=*/true, StaticPoints>;

BgRing ring_of(const PreparedBox& p, double ox, double oy) {
  BgRing r;
  for (int i = 0; i < 4; ++i) r.push_back(BgPoint(p.corners[i][0] - ox, p.corners[i][1] - oy));
  r.push_back(r.front());
  return r;
}
}  // namespace

double bev_intersection_area_boost(const PreparedBox& a, const PreparedBox& b) {
  if (circles_apart(a, b)) return 0.0;
  const BgRing ra = ring_of(a, a.cx, a.cy), rb = ring_of(b, a.cx, a.cy);
  thread_local std::vector<BgRing> out;  // reused: no allocation for the output after the first call
  out.clear();
  bg::intersection(ra, rb, out);
  double area = 0.0;
  for (const auto& r : out) area += bg::area(r);
  return std::clamp(area, 0.0, std::min(a.area(), b.area()));
}

double vertical_overlap(const PreparedBox& a, const PreparedBox& b, OverlapMode mode) {
  double top, bottom;
  if (mode == OverlapMode::reference) {  // the reference code's [cz - h, cz]
    top = std::min(a.cz, b.cz);
    bottom = std::max(a.cz - a.h, b.cz - b.h);
  } else {
    top = std::min(a.cz + 0.5 * a.h, b.cz + 0.5 * b.h);
    bottom = std::max(a.cz - 0.5 * a.h, b.cz - 0.5 * b.h);
  }
  return std::max(0.0, top - bottom);
}

namespace {
double iou_from_area(const PreparedBox& a, const PreparedBox& b, double area, OverlapMode mode) {
  if (area <= 0.0) return 0.0;
  double inter, uni;
  if (mode == OverlapMode::bev) {
    inter = area;
    uni = a.area() + b.area() - area;
  } else {
    inter = area * vertical_overlap(a, b, mode);
    uni = a.volume() + b.volume() - inter;
  }
  if (inter <= 0.0) return 0.0;
  return std::clamp(inter / uni, 0.0, 1.0);
}
}  // namespace

double overlap(const PreparedBox& a, const PreparedBox& b, OverlapMode mode) {
  if (identical(a, b)) return 1.0;
  return iou_from_area(a, b, bev_intersection_area(a, b), mode);
}

double overlap(const Box& a, const Box& b, OverlapMode mode) {
  return overlap(PreparedBox::from(a), PreparedBox::from(b), mode);
}

double overlap_boost(const PreparedBox& a, const PreparedBox& b, OverlapMode mode) {
  if (identical(a, b)) return 1.0;
  return iou_from_area(a, b, bev_intersection_area_boost(a, b), mode);
}

double center_error(const PreparedBox& a, const PreparedBox& b, ErrorMode mode) {
  const double dx = a.cx - b.cx, dy = a.cy - b.cy, dz = mode == ErrorMode::center3d ? a.cz - b.cz : 0.0;
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

double center_error(const Box& a, const Box& b, ErrorMode mode) {
  return center_error(PreparedBox::from(a), PreparedBox::from(b), mode);
}

void check_box(const Box& box, const std::string& file, const std::string& where, std::string_view what) {
  if (box.is_valid()) return;
  std::string problem = std::string(what) + " box is degenerate: ";
  if (!box.center.allFinite() || !box.wlh.allFinite() || !box.orientation.coeffs().allFinite())
    problem += "a field is not finite (NaN or infinity)";
  else if ((box.wlh.array() <= 0.0).any())
    problem += "size [w, l, h] = [" + std::to_string(box.wlh.x()) + ", " + std::to_string(box.wlh.y()) + ", " +
               std::to_string(box.wlh.z()) + "] has a value <= 0";
  else
    problem += "rotation quaternion is not unit (norm " + std::to_string(box.orientation.norm()) + ")";
  throw InputError(file, where, problem);
}

}  // namespace sot::eval

#pragma once
// Per-frame quantities of the OPE protocol (PROTOCOL section 3): 3D IoU of two boxes and the
// distance between their centres.
//
// Overlap = bird's-eye footprint intersection (oriented rectangles) x vertical overlap, over the
// union volume. The vertical overlap depends on the mode:
//   reference: intervals [cz - h, cz] (what the Open3DSOT / P2P evaluation code computes; default)
//   centred:   intervals [cz - h/2, cz + h/2] (the geometric box)
//   bev:       footprint IoU only (intersection area over union area)
// The footprint intersection has two implementations: an exact convex clipping of one rectangle by
// the other's four half-planes (fast path, used by the engine) and Boost.Geometry (the oracle the
// tests compare against). Both return exactly 0 when the bounding circles do not meet.
#include <string>
#include <string_view>

#include "src/core/box.hpp"

namespace sot::eval {

enum class OverlapMode { reference, centred, bev };
enum class ErrorMode { center3d, center_bev };

/// "reference" | "centred" | "bev"; throws std::invalid_argument for anything else.
OverlapMode parse_overlap_mode(std::string_view text);
std::string_view to_string(OverlapMode mode);
/// "3d" | "bev"; throws std::invalid_argument for anything else.
ErrorMode parse_error_mode(std::string_view text);
std::string_view to_string(ErrorMode mode);
/// One line saying exactly what the mode computes (for report headers).
std::string describe(OverlapMode mode);
std::string describe(ErrorMode mode);

/// A box reduced to what the overlap needs, prepared once per box (yaw -> cos/sin, footprint
/// corners, bounding-circle radius). Upright boxes only: the footprint uses the heading about +z.
struct PreparedBox {
  double cx = 0, cy = 0, cz = 0;  ///< centre [m]
  double w = 0, l = 0, h = 0;     ///< width, length, height [m]
  double cos_yaw = 1, sin_yaw = 0;
  double radius = 0;              ///< half diagonal of the footprint [m]
  double corners[4][2] = {};      ///< footprint, counter-clockwise (Box::bev_footprint order)

  static PreparedBox from(const Box& box);
  double area() const { return w * l; }
  double volume() const { return w * l * h; }
};

/// Footprint intersection area [m^2], exact convex clipping (fast path).
double bev_intersection_area(const PreparedBox& a, const PreparedBox& b);
/// Footprint intersection area [m^2] by Boost.Geometry polygon intersection (oracle).
double bev_intersection_area_boost(const PreparedBox& a, const PreparedBox& b);

/// Vertical overlap length of the two boxes in the mode [m] (unused for bev).
double vertical_overlap(const PreparedBox& a, const PreparedBox& b, OverlapMode mode);

/// IoU in [0, 1]. Exactly 1 for bitwise-identical boxes. Boxes must be valid (checked by callers
/// that know the tracklet and frame; see check_box).
double overlap(const PreparedBox& a, const PreparedBox& b, OverlapMode mode);
double overlap(const Box& a, const Box& b, OverlapMode mode = OverlapMode::reference);
/// The same with Boost.Geometry for the footprint (oracle, slower).
double overlap_boost(const PreparedBox& a, const PreparedBox& b, OverlapMode mode);

/// Distance between the centres [m]: 3D, or in the xy plane.
double center_error(const PreparedBox& a, const PreparedBox& b, ErrorMode mode);
double center_error(const Box& a, const Box& b, ErrorMode mode = ErrorMode::center3d);

/// Throws InputError(file, where, ...) when the box has a non-finite field, a size <= 0 or a
/// quaternion that is not unit: `what` says which box ("ground truth" / "prediction").
void check_box(const Box& box, const std::string& file, const std::string& where, std::string_view what);

}  // namespace sot::eval

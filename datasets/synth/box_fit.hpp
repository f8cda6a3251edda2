#pragma once
// How an annotation box fits the LiDAR points inside it: the gap between the extreme inside
// points and the box faces, and how many points change sides when every box is scaled by 0.999
// or 1.001. Real annotation boxes have slack (the surface lies a few centimetres inside the
// faces); a box drawn exactly at the object's surface has points on its faces, and then the order
// of arithmetic decides whether they count (tests/synth/box_fit_test.cpp measures both on the
// real frame).
#include <Eigen/Core>

#include "src/core/box.hpp"

namespace sot::synth {

/// Gaps from the extreme points inside a box to its faces [m], in the box frame. A box is seen
/// from one side, so the far faces have no points near them: per horizontal axis the smaller of
/// the two gaps is the slack on the visible side.
struct BoxFit {
  int points = 0;            ///< points inside (devkit rule)
  double length_gap = 0.0;   ///< min over the front and back faces of (l/2 - |extreme x|) [m]
  double width_gap = 0.0;    ///< min over the left and right faces of (w/2 - |extreme y|) [m]
  double top_gap = 0.0;      ///< h/2 - max z [m]
  double bottom_gap = 0.0;   ///< min z + h/2 [m]
};

/// The fit of one box to the points (3 x N, same frame as the box). points = 0 leaves the gaps 0.
BoxFit box_fit(const Box& box, const Eigen::Matrix3Xd& xyz);

/// Points inside boxes at scale 1, 0.999 and 1.001 (summed over boxes).
struct ScalingSensitivity {
  long inside = 0, inside_shrunk = 0, inside_grown = 0;

  void add(const Box& box, const Eigen::Matrix3Xd& xyz);
  void merge(const ScalingSensitivity& o) {
    inside += o.inside, inside_shrunk += o.inside_shrunk, inside_grown += o.inside_grown;
  }
  /// Share of the inside points that leave when the boxes shrink by 0.1%.
  double shrink_share() const { return inside ? double(inside - inside_shrunk) / double(inside) : 0.0; }
  /// Points that enter when the boxes grow by 0.1%, as a share of the inside points.
  double grow_share() const { return inside ? double(inside_grown - inside) / double(inside) : 0.0; }
};

}  // namespace sot::synth

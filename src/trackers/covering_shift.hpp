#pragma once
// The re-centring shared by the point trackers (m2track-style, p2p-style): the smallest shift of a
// box, along its own x and y, that makes it cover its target's points. Each axis takes the points'
// q and 1-q quantiles as their extent (a few stray points do not count), moves the box as little
// as puts that extent inside it (the extent's middle when it is longer than the box), and clamps
// the shift to +-max_shift. A box already on its object is not moved; one that runs ahead of or
// lags behind its points is pulled back onto them.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace sot::trackers {

/// The q-quantile of v (v reordered).
inline double quantile(std::vector<double>& v, double q) {
  const auto k = static_cast<std::size_t>(std::floor(q * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

/// The smallest shift along one box axis that puts the [lo, hi] extent inside [-half, half]; the
/// extent's middle when it is longer than the box.
inline double covering_shift(double lo, double hi, double half) {
  const double a = hi - half, b = lo + half;
  return a <= b ? std::clamp(0.0, a, b) : (lo + hi) / 2;
}

/// The covering shift (x, y) of a box of half extents `half_x` (along its length) and `half_y`
/// for `local`, its target's points in its own frame (at least one column).
template <class Derived>
Eigen::Vector2d covering_shift_xy(const Eigen::MatrixBase<Derived>& local, double half_x, double half_y, double q,
                                  double max_shift) {
  Eigen::Vector2d shift;
  std::vector<double> v(static_cast<std::size_t>(local.cols()));
  for (int axis = 0; axis < 2; ++axis) {
    for (Eigen::Index i = 0; i < local.cols(); ++i) v[static_cast<std::size_t>(i)] = static_cast<double>(local(axis, i));
    const double lo = quantile(v, q), hi = quantile(v, 1.0 - q);
    shift(axis) = std::clamp(covering_shift(lo, hi, axis == 0 ? half_x : half_y), -max_shift, max_shift);
  }
  return shift;
}

}  // namespace sot::trackers

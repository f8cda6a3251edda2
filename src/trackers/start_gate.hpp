#pragma once
// The start gate: a box that has held still for `settle_frames` frames in a row may not take a
// first step longer than `start_max_m` (why, and what it measured: README.md here, "The start
// gate"). It follows the boxes the tracker gives, not the references it is handed, so that it
// means the same in the protocol's loop and with the previous GT box as the reference. Trackers
// keep one gate per tracklet, started in init().
#include <Eigen/Core>

#include "src/core/params.hpp"

namespace sot::trackers {

class StartGate {
 public:
  static constexpr double kStillM = 0.05;  ///< [m] a step this short is holding still (a correlation's sub-cell jitter)

  StartGate() = default;
  StartGate(int settle_frames, double start_max_m) : settle_frames_(settle_frames), start_max_m_(start_max_m) {}

  /// A new tracklet whose first box is centred at `centre`.
  void start(const Eigen::Vector3d& centre) {
    last_ = centre;
    still_ = 0;
  }
  /// Whether the tracker may give a box centred at `centre` (bird's-eye distance to its last box).
  bool allows(const Eigen::Vector3d& centre) const {
    return settle_frames_ <= 0 || still_ < settle_frames_ || (centre - last_).head<2>().norm() <= start_max_m_;
  }
  /// Records the box the tracker gave.
  void record(const Eigen::Vector3d& centre) {
    still_ = (centre - last_).head<2>().norm() < kStillM ? still_ + 1 : 0;
    last_ = centre;
  }
  int still_frames() const { return still_; }

 private:
  int settle_frames_ = 0;     ///< frames the box must have held still for the gate to apply (0: never)
  double start_max_m_ = 1.0;  ///< [m] the longest first step of a settled box
  int still_ = 0;             ///< frames in a row the box held still
  Eigen::Vector3d last_ = Eigen::Vector3d::Zero();  ///< the centre of the last box given
};

/// Declares a tracker's two start-gate parameters in its schema, with the same keys, bounds and
/// meaning in every tracker that has the gate; the defaults are the tracker's.
template <class P>
params::Schema<P>& start_gate_fields(params::Schema<P>& schema, int P::*settle_frames, double P::*start_max_m) {
  using params::Range;
  return schema
      .field("settle_frames", settle_frames, "",
             "the start gate (src/trackers/start_gate.hpp): after this many frames in a row in which the box held still, a step longer "
             "than start_max_m is refused and the box holds still (0: no gate)",
             Range::between(0, 100000))
      .field("start_max_m", start_max_m, "m", "the start gate's longest first step of a settled box", Range::between(0, 100));
}

}  // namespace sot::trackers

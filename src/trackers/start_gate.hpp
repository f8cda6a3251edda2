#pragma once
// The start gate: a target whose box has held still for `settle_frames` frames in a row cannot
// cover more than `start_max_m` in the next frame. A car starting hard (4 m/s^2) covers 0.5 m in
// one keyframe step (0.5 s, the protocol's 2 Hz); a longer first step of a settled box is a
// distractor: a car passing a parked one enters the search region, the tracker calls the target
// moving, its box follows the passing car, and the motion repeats over the following frames (the
// static tracklets' along-heading error, src/eval's drift diagnostics, measured it). Refused
// steps leave the box where it was. Trackers keep one gate per tracklet (made in init()).
namespace sot::trackers {

struct StartGate {
  StartGate() = default;
  StartGate(int settle, double max_m) : settle_frames(settle), start_max_m(max_m) {}

  int settle_frames = 0;     ///< frames the box must have held still for the gate to apply (0: never)
  double start_max_m = 1.0;  ///< [m] the longest first step of a settled box

  /// Whether a step of `step_m` [m] from the current box may be taken.
  bool allows(double step_m) const { return settle_frames <= 0 || still_ < settle_frames || step_m <= start_max_m; }
  /// Records the step the tracker took; one shorter than kStillM counts as holding still.
  void record(double step_m) { still_ = step_m < kStillM ? still_ + 1 : 0; }
  static constexpr double kStillM = 0.05;  ///< [m] a step this short is holding still (a correlation's sub-cell jitter)
  void reset() { still_ = 0; }
  int still_frames() const { return still_; }

 private:
  int still_ = 0;  ///< frames in a row with no step
};

}  // namespace sot::trackers

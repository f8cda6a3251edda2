#pragma once
// `m2track-style`: a classical, learning-free re-creation of M2Track's motion-centric tracking
// (README.md here): segment the target in frame t-1, register it onto frame t's candidates for
// the relative motion (dx, dy, dz, dyaw), decide static or moving, move the reference box, refine
// it from the segmented frame-t points; the damped constant velocity of the past boxes when the
// points are too few. It is not the trained M2Track and is named so in every report.
#include <optional>

#include <Eigen/Core>

#include "src/trackers/m2track_style/params.hpp"
#include "src/trackers/m2track_style/registration.hpp"
#include "src/trackers/start_gate.hpp"
#include "src/trackers/tracker.hpp"

namespace sot::trackers {

/// What one step decided (for tests and diagnostics).
enum class M2TrackState { fallback, static_target, moving };

class M2TrackStyleTracker : public Tracker {
 public:
  explicit M2TrackStyleTracker(const M2TrackParams& params);
  void init(const contracts::Frame& frame, const contracts::FirstBox& first) override;
  TrackOutput track(const contracts::Frame& frame, const Box& reference) override;

  M2TrackState last_state() const { return state_; }
  /// The relative motion of the last step, in the reference box's frame.
  const m2track::Motion& last_motion() const { return motion_; }
  /// Target points of frame t-1 (or the template) and candidates of frame t in the last step.
  int last_source_points() const { return source_points_; }
  int last_candidate_points() const { return candidate_points_; }

 private:
  /// Stores frame t's search-region points (global) for the next step.
  void remember(const contracts::Frame& frame, const Box& box);
  /// The raw points of frame.points come first; this many (the rest are virtual cues).
  Eigen::Index raw_count(const contracts::Frame& frame) const;
  m2track::Motion motion_prior(const Box& reference) const;

  M2TrackParams params_;
  m2track::RegistrationSettings registration_;
  Eigen::Matrix3Xd previous_raw_;      ///< frame t-1 raw points near its box, global frame
  Eigen::Matrix3Xd previous_cues_;     ///< frame t-1 virtual cues near its box, global frame
  std::optional<Box> previous_reference_;  ///< the reference box of the last step (box t-2)
  Eigen::Matrix3Xd template_;          ///< the last segment with enough points, in its box's frame
  int template_age_ = 0;               ///< steps since template_ was taken
  StartGate start_;                    ///< refuses a settled box's implausibly long first step
  M2TrackState state_ = M2TrackState::fallback;
  m2track::Motion motion_;
  int source_points_ = 0, candidate_points_ = 0;
};

}  // namespace sot::trackers

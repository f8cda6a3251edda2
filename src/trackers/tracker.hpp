#pragma once
// The tracker contract: a tracker is initialised once with the first frame of a tracklet and its
// ground-truth box (the protocol's only ground truth a tracker sees), then gives one box per later
// frame. It sees the dataset-independent Frame (src/contracts/frame.hpp): raw points, or raw points
// followed by virtual cues, through the same members, so a tracker that reads only `points.xyz`
// cannot tell whether cues are on (`source` tells raw from cue for a tracker that wants it).
//
// The runner (src/runner) owns everything around it: which previous box is the reference (the
// tracker's own previous result, the protocol, or the previous ground-truth box, an upper-bound
// diagnostic, as Open3DSOT's `reference_BB`), the box size (it keeps the first box's size whatever
// the tracker returns), the check that every returned box is finite, and the records.
#include <memory>
#include <stdexcept>
#include <string>

#include "src/contracts/frame.hpp"
#include "src/core/box.hpp"

namespace sot::trackers {

/// What a tracker gives for one frame.
struct TrackOutput {
  Box box;                 ///< global frame; size = the first box's (the runner enforces it)
  bool fallback = false;   ///< the motion prior was used (too few points, no answer)
  int points_used = 0;     ///< points the estimate rests on (diagnostic)
};

class Tracker {
 public:
  virtual ~Tracker() = default;
  /// Frame 0 of a tracklet and its ground-truth box. Called once, before any track().
  virtual void init(const contracts::Frame& frame, const contracts::FirstBox& first) = 0;
  /// The next frame. `reference` is the previous box the runner chose (see the header comment),
  /// with the first box's size. Must return a finite box; throws TrackerError when it cannot.
  virtual TrackOutput track(const contracts::Frame& frame, const Box& reference) = 0;
};

/// A tracker that cannot go on (an external client that died, a replay file without the frame).
/// The runner records it with the tracklet and the frame and goes on with the next tracklet
/// (or stops, with --strict).
class TrackerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A tracker stopped from outside the run: its program ended by SIGINT, SIGTERM or SIGHUP, which
/// is what a scheduler sends when it stops or requeues the run (and this process gets the same
/// signal a moment later). Not an outcome of the tracklet: the runner records nothing for it and
/// stops, so --resume computes it again instead of keeping a failure that never happened.
class TrackerStopped : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sot::trackers

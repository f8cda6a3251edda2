#pragma once
// A tracklet's run as three named steps, each a plain function (kiss-icp's pipeline habit):
//
//   frames_of(dataset, tracklet)  ->  with_cues(frames, variant)  ->  track(frames, tracker)
//
// 1. frames_of reads each tracklet frame as a Frame (src/contracts), scan included when asked;
// 2. with_cues adds a cue variant's virtual cues to each (nothing when the variant has cues off);
// 3. track runs one tracker over them (OPE, PROTOCOL section 3): frame 0 is the ground-truth first
//    box; every later frame goes to the tracker with the reference box of the chosen mode.
// The caches are lookups around the steps, never inside the loop: the keyframe cache around the
// first two (KeyframeCache: a keyframe's frame is shared by every tracklet through it), the cue
// cache around the cues of step 2, the track cache around step 3 (run_experiment.cpp). Tests and
// `sotbench run` go through the same three functions. The runner, not the tracker, holds the
// ground truth: it picks previous-GT reference boxes in that mode, counts the points in each
// frame's GT box (the records' num_points_with_cues) and keeps the first box's size on every output.
#include <memory>
#include <string>
#include <vector>

#include "src/contracts/dataset.hpp"
#include "src/contracts/frame.hpp"
#include "src/core/error.hpp"
#include "src/cues/cache.hpp"
#include "src/cues/keyframe_cues.hpp"
#include "src/runner/experiment_config.hpp"
#include "src/runner/keyframe_cache.hpp"
#include "src/trackers/tracker.hpp"

namespace sot::runner {

/// "tracklet TOKEN frame i (sample TOKEN)": how every failure of a tracklet frame is named.
std::string frame_name(const contracts::Tracklet& tracklet, std::size_t i);

/// The frames of one tracklet, in its order (shared: a keyframe's frame serves every tracklet).
using Frames = std::vector<std::shared_ptr<const contracts::Frame>>;

/// An InputError of frames_of or with_cues (a bad scan or mask file), with the tracklet frame it
/// happened at; its message is the original's.
class FrameInputError : public InputError {
 public:
  FrameInputError(const InputError& e, std::size_t frame) : InputError(e), frame_(frame) {}
  std::size_t frame() const { return frame_; }

 private:
  std::size_t frame_;
};

/// Step 1: every frame of `tracklet`, its scan read when `points` (false for trackers that use no
/// points, TrackerSpec::uses_points). Through `cache` when given. Throws FrameInputError for a bad
/// scan (naming the file and sample_data).
Frames frames_of(const contracts::Dataset& dataset, const contracts::Tracklet& tracklet, bool points,
                 KeyframeCache* cache = nullptr);

/// Where step 2 looks things up: the keyframe cache (the entry of the variant's index) and the cue
/// cache (`sotbench run --cue-cache DIR`: a keyframe's cues read back bit-identical from an earlier
/// run instead of generated). Each may be null.
struct CueLookups {
  KeyframeCache* frames = nullptr;
  int variant_index = 0;  ///< the keyframe cache's entry of this variant (>= 0)
  cues::CueCache* cues = nullptr;
};

/// Step 2: the frames with the variant's cues (the same frames when its cues are off or the
/// frames hold no points). Throws FrameInputError for a missing or malformed mask file.
/// The annotated boxes of oracle masks are looked up in `dataset` by cues::keyframe_cues (the runner
/// holds them; a tracker never sees them).
Frames with_cues(const contracts::Dataset& dataset, const Frames& frames, const contracts::Tracklet& tracklet, const CueVariant& variant,
                 const CueLookups& lookups = {});

/// One frame's share of step 2, for commands that draw a single frame (render-tracklets):
/// cues::keyframe_cues + cues::append_cues, nothing when the variant has cues off.
void add_cues(contracts::Frame& frame, const cues::KeyframeOrigin& origin, const CueVariant& variant, cues::CueCache* cache = nullptr);

struct FrameResult {
  trackers::TrackOutput output;  ///< frame 0: the first box
  int points_in_gt_box = -1;     ///< raw + cue points inside the frame's GT box (-1: not counted)
  int cues = 0;                  ///< cue points of the frame
};

struct TrackletResult {
  std::vector<FrameResult> frames;  ///< one per tracklet frame
  double seconds = 0;               ///< wall time of the tracker calls (diagnostic)
};

/// A TrackerError of track, with the tracklet frame it happened at.
class TrackletFrameError : public trackers::TrackerError {
 public:
  TrackletFrameError(const std::string& message, std::size_t frame) : trackers::TrackerError(message), frame_(frame) {}
  std::size_t frame() const { return frame_; }

 private:
  std::size_t frame_;
};

/// Step 3, the one tracking loop: `tracker` over `frames` (frames[i] is tracklet frame i).
/// `count_points`: fill points_in_gt_box and cues (the frames hold points). Throws
/// TrackletFrameError, naming the tracklet and the frame, for a tracker that throws a
/// TrackerError or returns a box that is not finite; std::invalid_argument when the sizes differ.
TrackletResult track(const contracts::Tracklet& tracklet, const Frames& frames, trackers::Tracker& tracker,
                     ReferenceMode reference = ReferenceMode::previous_result, bool count_points = true);

}  // namespace sot::runner

#pragma once
// A tracklet's run as three named steps, each a plain function (kiss-icp's pipeline habit):
//
//   frames_of(dataset, tracklet)  ->  with_cues(frames, variant)  ->  track(frames, tracker)
//
// 1. frames_of reads each tracklet frame as a Frame (src/contracts, read_frame per frame), scan
//    included when asked;
// 2. with_cues adds a cue variant's virtual cues to each (add_cues per frame; nothing when the
//    variant has cues off);
// 3. track runs one tracker over them (OPE, PROTOCOL section 3): frame 0 is the ground-truth first
//    box; every later frame goes to the tracker with the reference box of the chosen mode.
// The steps know no cache. run_experiment.cpp wraps them: the keyframe cache around read_frame and
// add_cues (KeyframeCache::get_or_make through each_frame: a keyframe's frame is shared by every
// tracklet), the track cache around step 3. The cue cache is the generator's own store of its
// results (cues::keyframe_cues), handed to add_cues. Tests and `sotbench run` go through the same
// functions. The runner, not the tracker, holds the
// ground truth: it picks previous-GT reference boxes in that mode, counts the points in each
// frame's GT box (the records' num_points_with_cues) and keeps the first box's size on every output.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "src/contracts/dataset.hpp"
#include "src/contracts/frame.hpp"
#include "src/core/error.hpp"
#include "src/cues/cache.hpp"
#include "src/cues/keyframe_cues.hpp"
#include "src/runner/experiment_config.hpp"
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

/// Step 1 for one frame: the keyframe of a tracklet frame, its scan read when `points` (false for
/// trackers that use no points, TrackerSpec::uses_points). The dataset's InputError for a bad scan.
contracts::Frame read_frame(const contracts::Dataset& dataset, const contracts::TrackletFrame& frame, bool points);

/// Step 2 for one frame: `raw` with the variant's virtual cues (cues::keyframe_cues: the oracle
/// boxes looked up there, never by the runner; read back from `cue_cache`, the generator's own
/// store of its results, when given). `raw` itself when the variant has cues off. load_masks'
/// InputError for a missing or malformed mask file.
contracts::Frame add_cues(contracts::Frame raw, const cues::KeyframeOrigin& origin, const CueVariant& variant,
                          cues::CueCache* cue_cache = nullptr);

/// The tracklet's frames, frame i made by `make(i)`: the one loop of steps 1 and 2, through which a
/// cache wraps a step (run_experiment.cpp gives KeyframeCache::get_or_make around read_frame and
/// add_cues). An InputError of frame i becomes a FrameInputError naming it.
using FrameMaker = std::function<std::shared_ptr<const contracts::Frame>(std::size_t i)>;
Frames each_frame(std::size_t count, const FrameMaker& make);

/// Step 1 for a tracklet, without caches: read_frame of every frame.
Frames frames_of(const contracts::Dataset& dataset, const contracts::Tracklet& tracklet, bool points);

/// Step 2 for a tracklet, without the keyframe cache: add_cues of every frame (the same frames when
/// the variant has cues off).
Frames with_cues(const contracts::Dataset& dataset, const Frames& frames, const contracts::Tracklet& tracklet, const CueVariant& variant,
                 cues::CueCache* cue_cache = nullptr);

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

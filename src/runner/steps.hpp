#pragma once
// The inner loop of every run: one tracker over one tracklet, frame by frame (OPE, PROTOCOL
// section 3). Frame 0 is the ground-truth first box; every later frame is read as a Frame
// (src/contracts), given its virtual cues when a cue hook is set, and passed to the tracker with
// the reference box of the chosen mode. The runner, not the tracker, holds the ground truth: it
// picks previous-GT reference boxes in that mode, counts the points in each frame's GT box (the
// records' num_points_with_cues) and keeps the first box's size on every output.
#include <functional>
#include <string>
#include <vector>

#include "datasets/nuscenes/dataset.hpp"
#include "datasets/nuscenes/tracklets.hpp"
#include "src/contracts/frame.hpp"
#include "src/trackers/tracker.hpp"

namespace sot::runner {

/// Where the reference (previous) box of frame t comes from (Open3DSOT's `reference_BB`).
enum class ReferenceMode {
  previous_result,  ///< the tracker's own box of frame t-1: the protocol (default)
  previous_gt,      ///< the ground-truth box of frame t-1: an upper-bound diagnostic
};
/// "previous_result" / "previous_gt" (the records' `vars` value).
std::string reference_mode_name(ReferenceMode mode);
/// Parses the names above; throws InputError naming `file` and `where`.
ReferenceMode parse_reference_mode(const std::string& text, const std::string& file, const std::string& where);

/// Adds the virtual cues of one frame to it (Frame::append_cues). Unset: cues off.
using CueHook = std::function<void(contracts::Frame& frame, const nuscenes::TrackletFrame& tracklet_frame)>;

struct TrackletOptions {
  ReferenceMode reference = ReferenceMode::previous_result;
  bool load_points = true;  ///< false for trackers that use no points (TrackerSpec::uses_points)
  CueHook cues;             ///< cue hook (empty: cues off); called only when load_points
};

struct FrameResult {
  trackers::TrackOutput output;  ///< frame 0: the first box
  int points_in_gt_box = -1;     ///< raw + cue points inside the frame's GT box (-1: not read)
  int cues = 0;                  ///< cue points of the frame
};

struct TrackletResult {
  std::vector<FrameResult> frames;  ///< one per tracklet frame
  double seconds = 0;               ///< wall time of the tracker calls (diagnostic)
};

/// A TrackerError of track_tracklet / track_frames, with the tracklet frame it happened at.
class TrackletFrameError : public trackers::TrackerError {
 public:
  TrackletFrameError(const std::string& message, std::size_t frame) : trackers::TrackerError(message), frame_(frame) {}
  std::size_t frame() const { return frame_; }

 private:
  std::size_t frame_;
};

/// Runs `tracker` over every frame of `tracklet`. Throws InputError for a bad scan (naming the
/// file and sample_data) and TrackerError, naming the tracklet and the frame, for a tracker that
/// throws one or returns a box that is not finite.
TrackletResult track_tracklet(const nuscenes::Dataset& dataset, const nuscenes::Tracklet& tracklet,
                              trackers::Tracker& tracker, const TrackletOptions& options = {});

/// The same loop over frames already read (*frames[i] is the Frame of tracklet.frames[i], with or
/// without cues), so several trackers and cue variants share one reading of a tracklet.
/// `count_points`: fill points_in_gt_box and cues (the frames hold points). Throws
/// TrackletFrameError as track_tracklet does; std::invalid_argument when the sizes differ.
TrackletResult track_frames(const nuscenes::Tracklet& tracklet, const std::vector<const contracts::Frame*>& frames,
                            trackers::Tracker& tracker, ReferenceMode reference, bool count_points);

}  // namespace sot::runner

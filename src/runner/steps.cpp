#include "src/runner/track_tracklet.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "datasets/nuscenes/frames.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"

namespace sot::runner {

std::string reference_mode_name(ReferenceMode mode) {
  return mode == ReferenceMode::previous_result ? "previous_result" : "previous_gt";
}

ReferenceMode parse_reference_mode(const std::string& text, const std::string& file, const std::string& where) {
  if (text == "previous_result") return ReferenceMode::previous_result;
  if (text == "previous_gt") return ReferenceMode::previous_gt;
  throw InputError(file, where, "expected previous_result or previous_gt, got " + quote_for_error(text));
}

namespace {

std::string frame_name(const nuscenes::Tracklet& t, std::size_t i) {
  return "tracklet " + t.instance_token.str() + " frame " + std::to_string(i) + " (sample " + t.frames[i].sample_token.str() + ")";
}

// The loop of both forms; `frame(i)` gives the Frame of tracklet frame i (read now or earlier).
template <class GetFrame>
TrackletResult run_loop(const nuscenes::Tracklet& tracklet, GetFrame&& frame, trackers::Tracker& tracker,
                        ReferenceMode reference_mode, bool count_points) {
  TrackletResult result;
  if (tracklet.frames.empty()) return result;
  const contracts::FirstBox first = nuscenes::first_box(tracklet);
  using clock = std::chrono::steady_clock;
  clock::duration spent{};
  const auto count = [&](const contracts::Frame& f, std::size_t i, FrameResult& r) {
    if (!count_points) return;
    r.points_in_gt_box = count_points_in_box(tracklet.frames[i].gt_box, f.points.xyz);
    r.cues = static_cast<int>(f.num_cues());
  };

  result.frames.resize(tracklet.frames.size());
  {
    const contracts::Frame& f0 = frame(0);
    FrameResult& r = result.frames[0];
    r.output.box = first.box;
    count(f0, 0, r);
    const auto t0 = clock::now();
    try {
      tracker.init(f0, first);
    } catch (const trackers::TrackerError& e) {
      throw TrackletFrameError(frame_name(tracklet, 0) + ": " + e.what(), 0);
    }
    spent += clock::now() - t0;
  }
  for (std::size_t i = 1; i < tracklet.frames.size(); ++i) {
    const contracts::Frame& f = frame(i);
    Box reference = reference_mode == ReferenceMode::previous_result ? result.frames[i - 1].output.box
                                                                     : tracklet.frames[i - 1].gt_box;
    reference.wlh = first.box.wlh;
    FrameResult& r = result.frames[i];
    const auto t0 = clock::now();
    try {
      r.output = tracker.track(f, reference);
    } catch (const trackers::TrackerError& e) {
      throw TrackletFrameError(frame_name(tracklet, i) + ": " + e.what(), i);
    }
    spent += clock::now() - t0;
    r.output.box.wlh = first.box.wlh;
    if (!r.output.box.center.allFinite() || !r.output.box.orientation.coeffs().allFinite() ||
        !(r.output.box.orientation.norm() > 0))
      throw TrackletFrameError(frame_name(tracklet, i) + ": the tracker returned a box that is not finite", i);
    if (std::abs(r.output.box.orientation.norm() - 1.0) > 1e-12) r.output.box.orientation.normalize();
    count(f, i, r);
  }
  result.seconds = std::chrono::duration<double>(spent).count();
  return result;
}

}  // namespace

TrackletResult track_tracklet(const nuscenes::Dataset& dataset, const nuscenes::Tracklet& tracklet,
                              trackers::Tracker& tracker, const TrackletOptions& options) {
  const nuscenes::FrameOptions frame_options{.load_points = options.load_points};
  contracts::Frame current;
  const auto read = [&](std::size_t i) -> const contracts::Frame& {
    current = nuscenes::make_frame(dataset, tracklet.frames[i], frame_options);
    if (options.load_points && options.cues) options.cues(current, tracklet.frames[i]);
    return current;
  };
  return run_loop(tracklet, read, tracker, options.reference, options.load_points);
}

TrackletResult track_frames(const nuscenes::Tracklet& tracklet, const std::vector<const contracts::Frame*>& frames,
                            trackers::Tracker& tracker, ReferenceMode reference, bool count_points) {
  if (frames.size() != tracklet.frames.size())
    throw std::invalid_argument("track_frames: " + std::to_string(frames.size()) + " frames for a tracklet of " +
                                std::to_string(tracklet.frames.size()));
  return run_loop(tracklet, [&](std::size_t i) -> const contracts::Frame& { return *frames[i]; }, tracker, reference, count_points);
}

}  // namespace sot::runner

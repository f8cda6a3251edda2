#include "src/runner/steps.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "src/cues/generator.hpp"

namespace sot::runner {

std::string frame_name(const contracts::Tracklet& t, std::size_t i) {
  return "tracklet " + t.instance_token.str() + " frame " + std::to_string(i) + " (sample " + t.frames[i].sample_token.str() + ")";
}

contracts::Frame read_frame(const contracts::Dataset& dataset, const contracts::TrackletFrame& frame, bool points) {
  return dataset.frame(frame.keyframe, points);
}

contracts::Frame add_cues(contracts::Frame raw, const cues::KeyframeOrigin& origin, const CueVariant& variant, cues::CueCache* cue_cache) {
  if (variant.cues) cues::append_cues(raw, cues::keyframe_cues(raw, origin, variant.masks, variant.points, variant.config, cue_cache));
  return raw;
}

Frames each_frame(std::size_t count, const FrameMaker& make) {
  Frames frames(count);
  for (std::size_t i = 0; i < count; ++i) {
    try {
      frames[i] = make(i);
    } catch (const InputError& e) {
      throw FrameInputError(e, i);
    }
  }
  return frames;
}

Frames frames_of(const contracts::Dataset& dataset, const contracts::Tracklet& tracklet, bool points) {
  return each_frame(tracklet.frames.size(), [&](std::size_t i) {
    return std::make_shared<const contracts::Frame>(read_frame(dataset, tracklet.frames[i], points));
  });
}

Frames with_cues(const contracts::Dataset& dataset, const Frames& frames, const contracts::Tracklet& tracklet, const CueVariant& variant,
                 cues::CueCache* cue_cache) {
  if (!variant.cues) return frames;
  return each_frame(frames.size(), [&](std::size_t i) {
    return std::make_shared<const contracts::Frame>(add_cues(*frames[i], {&dataset, tracklet.frames[i].keyframe}, variant, cue_cache));
  });
}

TrackletResult track(const contracts::Tracklet& tracklet, const Frames& frames, trackers::Tracker& tracker, ReferenceMode reference_mode,
                     bool count_points) {
  if (frames.size() != tracklet.frames.size())
    throw std::invalid_argument("track: " + std::to_string(frames.size()) + " frames for a tracklet of " +
                                std::to_string(tracklet.frames.size()));
  TrackletResult result;
  if (tracklet.frames.empty()) return result;
  const contracts::FirstBox first = contracts::first_box(tracklet);
  using clock = std::chrono::steady_clock;
  clock::duration spent{};
  const auto count = [&](const contracts::Frame& f, std::size_t i, FrameResult& r) {
    if (!count_points) return;
    r.points_in_gt_box = count_points_in_box(tracklet.frames[i].gt_box, f.points.xyz);
    r.cues = static_cast<int>(f.num_cues());
  };

  result.frames.resize(tracklet.frames.size());
  {
    const contracts::Frame& f0 = *frames[0];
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
    const contracts::Frame& f = *frames[i];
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

}  // namespace sot::runner

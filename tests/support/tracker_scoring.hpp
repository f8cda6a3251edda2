#pragma once
// Scores a tracker on the tracklets of a dataset with the OPE engine's functions (eval/overlap,
// eval/ope_metrics), through the runner's own steps (src/runner/steps.hpp), with or without
// virtual cues from the dataset's mask files; and the reports' first-box floor. Used by the
// tracker tests and bench_m2track.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "datasets/nuscenes/dataset.hpp"
#include "datasets/nuscenes/tracklets.hpp"
#include "eval/floors.hpp"
#include "eval/ope_metrics.hpp"
#include "eval/tracklet_adapter.hpp"
#include "eval/overlap.hpp"
#include "src/cues/config.hpp"
#include "src/cues/generator.hpp"
#include "src/masks/mask_source.hpp"
#include "src/runner/steps.hpp"
#include "src/trackers/tracker.hpp"

namespace sot::testing {

/// How a test runs a tracklet: the reference mode, whether scans are read (false for trackers that
/// use no points) and the cues (a cue configuration: cues from the dataset's mask files; none: off).
struct StepOptions {
  runner::ReferenceMode reference = runner::ReferenceMode::previous_result;
  bool points = true;
  std::optional<cues::CueConfig> cues;
};

/// The runner's cue variant of the dataset's mask files with `config`.
inline runner::CueVariant mask_file_variant(const cues::CueConfig& config = {}) {
  runner::CueVariant v;
  v.label = "cues-on";
  v.cues = true;
  v.config = config;
  return v;
}

/// One tracklet through the runner's three steps, as `sotbench run` takes it (without its caches).
inline runner::TrackletResult track_tracklet(const nuscenes::Dataset& dataset, const contracts::Tracklet& tracklet,
                                             trackers::Tracker& tracker, const StepOptions& options = {}) {
  runner::Frames frames = runner::frames_of(dataset, tracklet, options.points);
  if (options.cues) frames = runner::with_cues(dataset, frames, tracklet, mask_file_variant(*options.cues));
  return runner::track(tracklet, frames, tracker, options.reference, options.points);
}

/// A tracker run over tracklets in a test and scored (runner::TrackerRun is a config's tracker entry).
struct ScoredRun {
  eval::OpeCounts counts;
  std::vector<std::vector<Box>> boxes;  ///< per tracklet, per frame
  long fallbacks = 0;
  double seconds = 0;  ///< tracker calls only
};

/// Runs a new tracker from `make` over each tracklet and scores every frame against its GT box.
inline ScoredRun run_tracker(const nuscenes::Dataset& dataset, const std::vector<contracts::Tracklet>& tracklets,
                              const std::function<std::unique_ptr<trackers::Tracker>()>& make,
                              const StepOptions& options = {}) {
  ScoredRun run;
  for (const auto& t : tracklets) {
    const auto tracker = make();
    const runner::TrackletResult r = track_tracklet(dataset, t, *tracker, options);
    run.seconds += r.seconds;
    std::vector<Box> boxes;
    for (std::size_t i = 0; i < r.frames.size(); ++i) {
      const Box& b = r.frames[i].output.box;
      boxes.push_back(b);
      run.fallbacks += r.frames[i].output.fallback ? 1 : 0;
      run.counts.add(eval::overlap(b, t.frames[i].gt_box), eval::center_error(b, t.frames[i].gt_box));
    }
    run.boxes.push_back(std::move(boxes));
  }
  return run;
}

/// The reports' first-box floor (eval/floors.hpp), scored over the tracklets.
inline eval::OpeCounts standing_still(const std::vector<contracts::Tracklet>& tracklets) {
  eval::OpeCounts c;
  for (const auto& t : tracklets) {
    const eval::GtTracklet gt = eval::gt_tracklet_of(t);
    for (std::size_t k = 0; k < t.frames.size(); ++k) {
      const Box b = eval::floor_box(eval::FloorKind::first_box, gt, k);
      c.add(eval::overlap(b, t.frames[k].gt_box), eval::center_error(b, t.frames[k].gt_box));
    }
  }
  return c;
}

inline std::vector<contracts::Tracklet> tracklets_of(const nuscenes::Dataset& dataset, const std::string& category) {
  return nuscenes::build_tracklets(dataset, nuscenes::SceneSelection{}, {category}).tracklets;
}

}  // namespace sot::testing

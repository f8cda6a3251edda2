#pragma once
// One pass of the cue generator over the keyframes of a selection, in parallel (TBB; results in
// keyframe order, so they do not depend on the thread count): per keyframe the points of every
// annotated box, raw and raw plus cues (src/cues/point_stats.hpp), and the fit of every cue
// against its own object's box (src/cues/association_quality.hpp). Used by `sotbench stats` and
// `sotbench cue-quality`.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "src/contracts/dataset.hpp"
#include "src/cues/association_quality.hpp"
#include "src/cues/config.hpp"
#include "src/cues/virtual_points.hpp"
#include "src/masks/mask_source.hpp"
#include "src/cues/point_stats.hpp"

namespace sot::app {

struct CuePassResult {
  std::vector<std::vector<cues::BoxPoints>> box_points;  ///< per keyframe, per box
  cues::AssociationQuality quality;                       ///< empty without cues
  std::size_t masks = 0, masks_with_lidar = 0;
  std::size_t without_file = 0;  ///< virtual points from files: keyframes that had none (no cues)
};

/// Calls work(i) for i = 0 .. count-1 in parallel (TBB, `threads`; 0 = all), with one progress line
/// on stderr named `progress` ("" = none): the one parallel keyframe pass of the commands over
/// keyframes (`cues`, `stats`, `cue-quality`). Results stored by index do not depend on the threads.
void parallel_keyframes(std::size_t count, int threads, const std::string& progress, const std::function<void(std::size_t)>& work);

/// `config` empty: raw counts only (no masks are read). `progress` names the command on the
/// stderr progress line ("" = none).
/// `points` from files: the cues are the files' (`config` then only says cues are counted).
CuePassResult run_cue_pass(const contracts::Dataset& dataset, const std::vector<contracts::Keyframe>& keyframes,
                           const std::optional<cues::CueConfig>& config, const masks::MaskSource& source,
                           const cues::VirtualPoints& points, int threads, const std::string& progress);

}  // namespace sot::app

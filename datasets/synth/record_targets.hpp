#pragma once
// Exact instance and annotation counts for table-only presets (trainval-meta: the real 64,386
// instances and 1,166,187 annotations). Scenes are generated with more candidates than needed;
// then per-scene targets that sum exactly to the totals are spread as evenly as each scene's
// candidates allow, and every scene is reduced to its targets by seeded rules: whole instances
// dropped (in a seeded order where short-lived instances tend to go first: ascending
// u * sqrt(length)), then leading / trailing annotations trimmed (instance drawn with weight =
// its annotations beyond the first, head or tail by a coin).
// Everything depends on the seed and the scene index only, never on the thread count.
#include <cstdint>
#include <vector>

#include "datasets/synth/scene.hpp"

namespace sot::synth {

/// Integers t[i] with lo[i] <= t[i] <= hi[i] and sum t = total, as even as the bounds allow:
/// t[i] = clamp(L, lo[i], hi[i]) for the largest level L that does not overshoot, plus one for
/// the first scenes (in order) that can still take one. Needs sum lo <= total <= sum hi.
std::vector<long> spread_evenly(const std::vector<long>& lo, const std::vector<long>& hi, long total);

/// What the reduction did, for the report and the tests.
struct ReductionSummary {
  long candidate_instances = 0, candidate_annotations = 0;  ///< before the reduction
  long instances = 0, annotations = 0;                      ///< after
  std::vector<long> scene_instances, scene_annotations;     ///< per-scene targets met
};

/// Reduces the scenes' instance and sample_annotation tables to exactly `instances` and
/// `annotations` records (0 = no target for that table: keep every instance, or every annotation
/// of the kept instances). Each scene's tables must be as SceneGenerator writes them: instances
/// with their annotation chains (prev / next, first / last token). Afterwards prev / next,
/// first_annotation_token, last_annotation_token and nbr_annotations are consistent again; tokens
/// are kept. Throws InputError (where "output.target_instances" / "output.target_annotations")
/// when the scenes have fewer candidates than asked.
ReductionSummary reduce_to_targets(std::vector<SceneResult>& scenes, long instances, long annotations, std::uint64_t seed);

}  // namespace sot::synth

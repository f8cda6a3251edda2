#pragma once
// The one place the runner computes virtual cues: a frame of a tracklet, one cue variant, the
// annotated boxes of the frame's sample (for oracle masks; the runner holds them, a tracker never
// sees them). With a cue cache (cues::CueCache, `sotbench run --cue-cache DIR`) the cues of a
// keyframe and variant are read back from an earlier run instead of generated (bit-identical).
#include <vector>

#include "src/contracts/frame.hpp"
#include "src/cues/cache.hpp"
#include "src/cues/oracle_masks.hpp"
#include "src/runner/experiment_config.hpp"

namespace sot::runner {

/// Adds the variant's cues to `frame` (nothing when the variant has cues off). Throws InputError
/// for a missing or malformed mask file (naming it and the sample_data). `cache` may be null.
void add_variant_cues(contracts::Frame& frame, const CueVariant& variant, const std::vector<cues::OracleBox>& sample_boxes,
                      cues::CueCache* cache = nullptr);

/// The records' experiment variables of a tracker run x cue variant (sorted by name): tracker,
/// cues, masks, strategy, lambda, resolution, association, reference ("-" where cues are off).
std::vector<std::pair<std::string, std::string>> run_vars(const TrackerRun& tracker, const CueVariant& variant,
                                                          ReferenceMode reference);

}  // namespace sot::runner

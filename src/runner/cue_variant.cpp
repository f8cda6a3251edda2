#include "src/runner/cue_variant.hpp"

#include <algorithm>

#include "src/cues/generator.hpp"
#include "src/cues/mask_source.hpp"

namespace sot::runner {

void add_variant_cues(contracts::Frame& frame, const CueVariant& variant, const std::vector<cues::OracleBox>& sample_boxes,
                      cues::CueCache* cache) {
  if (!variant.cues) return;
  const cues::CueSet set = cues::cues_for(frame, variant.masks, sample_boxes, variant.config, cache);
  cues::append_cues(frame, set);
}

std::vector<std::pair<std::string, std::string>> run_vars(const TrackerRun& tracker, const CueVariant& variant,
                                                          ReferenceMode reference) {
  const bool on = variant.cues;
  std::vector<std::pair<std::string, std::string>> vars{
      {"association", on ? variant.config.association : "-"},
      {"cues", on ? "on" : "off"},
      {"lambda", on ? std::to_string(variant.config.lambda) : "-"},
      {"masks", on ? variant.masks.name() : "-"},
      {"reference", reference_mode_name(reference)},
      {"resolution", on ? (variant.resolution.empty() ? "native" : variant.resolution) : "-"},
      {"strategy", on ? std::to_string(variant.config.strategy) : "-"},
      {"tracker", tracker.label},
  };
  std::sort(vars.begin(), vars.end());
  return vars;
}

}  // namespace sot::runner

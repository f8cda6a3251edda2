#include "src/cues/keyframe_cues.hpp"

#include "datasets/nuscenes/keyframes.hpp"
#include "src/core/error.hpp"

namespace sot::cues {

std::vector<masks::OracleBox> mask_boxes(const KeyframeOrigin& origin, const masks::MaskSource& source) {
  if (source.kind != masks::MaskSource::Kind::oracle) return {};
  if (!origin.dataset || origin.sample == nuscenes::kNone)
    throw InputError("", "masks oracle", "oracle masks need the frame's dataset and sample (their annotated boxes); this frame has none");
  return nuscenes::oracle_boxes(nuscenes::annotated_keyframe(*origin.dataset, origin.sample));
}

CueSet keyframe_cues(const contracts::Frame& frame, const KeyframeOrigin& origin, const masks::MaskSource& source,
                     const CueConfig& config, CueCache* cache) {
  const std::vector<masks::OracleBox> boxes = mask_boxes(origin, source);
  return cache ? cache->get_or_generate(frame, source, boxes, config) : generate_cues(frame, masks::load_masks(frame, source, boxes), config);
}

}  // namespace sot::cues

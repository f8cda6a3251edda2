#include "src/cues/keyframe_cues.hpp"

#include "src/core/error.hpp"

namespace sot::cues {

std::vector<masks::OracleBox> oracle_boxes(const contracts::Dataset& dataset, const std::vector<contracts::AnnotatedBox>& boxes) {
  std::vector<masks::OracleBox> out;
  for (const contracts::AnnotatedBox& b : boxes) {
    std::string label = dataset.mask_label(b.category);
    out.push_back({b.box, label.empty() ? b.category : label, b.token.str()});
  }
  return out;
}

std::vector<masks::OracleBox> mask_boxes(const KeyframeOrigin& origin, const masks::MaskSource& source) {
  if (source.kind != masks::MaskSource::Kind::oracle) return {};
  if (!origin.dataset)
    throw InputError("", "masks oracle", "oracle masks need the frame's dataset and sample (their annotated boxes); this frame has none");
  return oracle_boxes(*origin.dataset, origin.dataset->annotations(origin.keyframe));
}

CueSet keyframe_cues(const contracts::Frame& frame, const KeyframeOrigin& origin, const masks::MaskSource& source,
                     const VirtualPoints& points, const CueConfig& config, CueCache* cache) {
  if (points.from_files()) {
    if (cache) return cache->get_or_read(frame, points);
    std::optional<CueSet> set = read_virtual_points(frame, points);
    if (set) return std::move(*set);
    CueSet none;
    none.without_file = true;
    return none;
  }
  const std::vector<masks::OracleBox> boxes = mask_boxes(origin, source);
  return cache ? cache->get_or_generate(frame, source, boxes, config) : generate_cues(frame, masks::load_masks(frame, source, boxes), config);
}

}  // namespace sot::cues

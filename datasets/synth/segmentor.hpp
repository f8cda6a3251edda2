#pragma once
// A simulated 2D instance segmentor: from a rendered camera view it produces the masks a real
// one (CenterNet2 on nuImages) would, with its errors: misses that rise with range and occlusion,
// boundary noise, merged neighbours, false positives and a score threshold.
#include <cstdint>
#include <string>
#include <vector>

#include "datasets/synth/camera_view.hpp"
#include "datasets/synth/segmentor_params.hpp"
#include "src/masks/mask_file.hpp"

namespace sot::synth {

/// What the segmentor knows about an agent id of the view.
struct ViewObject {
  std::string segmentor_class;  ///< nuImages class, "" for agents the segmentor has no class for
  double distance = 0.0;        ///< camera to object centre [m]
};

/// The masks of one camera image. Deterministic in `seed`. Instances come in decreasing score order.
/// `objects` is indexed by agent id and must cover every id of the view. The instances' boxes are
/// the segmentor's (jittered) boxes; each mask lies inside its box. The file's width and height are
/// the view's; its sample_data_token is left for the caller to fill.
masks::MaskFile simulate_segmentor(const RenderedView& view, const std::vector<ViewObject>& objects,
                                   const SegmentorParams& params, std::uint64_t seed);

/// The same masks (same draws, same bytes) with, per instance, the agent id of the view it shows:
/// for neighbours merged into one mask the member with most visible pixels (ties: the lower id),
/// -1 for a false positive. The generator turns the ids into sample_annotation tokens
/// (MaskInstance::annotation) once the scene's tokens are known.
struct SegmentorOutput {
  masks::MaskFile masks;
  std::vector<int> source_agent;  ///< aligned with masks.instances
};
SegmentorOutput simulate_segmentor_with_sources(const RenderedView& view, const std::vector<ViewObject>& objects,
                                                const SegmentorParams& params, std::uint64_t seed);

}  // namespace sot::synth

#pragma once
// A simulated 2D instance segmentor: from a rendered camera view it produces the masks a real
// one (CenterNet2 on nuImages) would, with its errors: misses that rise with range and occlusion,
// boundary noise, merged neighbours, false positives and a score threshold.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "datasets/synth/camera_view.hpp"
#include "src/masks/mask_file.hpp"

namespace sot::synth {

/// Error model of the simulated segmentor (values are filled by the preset; units in comments).
struct SegmentorParams {
  // (fields are defined by the segmentor implementation; every field has a default and a unit)
  double score_threshold = 0.05;  ///< masks below this score are dropped (MVP: 0.05)
};

/// Reads the preset's "segmentor" block; unknown keys are an InputError naming the key.
SegmentorParams segmentor_params_from_json(const nlohmann::json& j);
nlohmann::json to_json(const SegmentorParams& p);

/// What the segmentor knows about an agent id of the view.
struct ViewObject {
  std::string segmentor_class;  ///< nuImages class, "" for agents the segmentor has no class for
  double distance = 0.0;        ///< camera to object centre [m]
};

/// The masks of one camera image. Deterministic in `seed`. Instances come in decreasing score order.
masks::MaskFile simulate_segmentor(const RenderedView& view, const std::vector<ViewObject>& objects,
                                   const SegmentorParams& params, std::uint64_t seed);

}  // namespace sot::synth

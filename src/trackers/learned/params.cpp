#include "src/trackers/learned/learned.hpp"
#include "src/trackers/start_gate.hpp"

namespace sot::trackers::learned {

const params::Schema<LearnedParams>& learned_params_schema() {
  using params::Range;
  static const params::Schema<LearnedParams> schema = [] {
    params::Schema<LearnedParams> s;
    s.field("weights", &LearnedParams::weights, "path",
            "weights file written by `sotbench train` (src/trackers/learned/README.md); \"\" = the untrained network of `seed` (tests only)")
        .field("points", &LearnedParams::points, "", "points sampled per frame; 0 = the number the weights were trained with (256 untrained)",
               Range::between(0, 65536))
        .field("seed", &LearnedParams::seed, "", "with the tracklet and sample tokens, seeds the point draws (and the untrained weights)")
        .field("min_points", &LearnedParams::min_points, "",
               "fewer current-frame points above the ground in the search region: the box holds still without the network (0: always run it)",
               Range::between(0, 65536))
        .field("moving_threshold", &LearnedParams::moving_threshold, "",
               "a target not called moving in the frame before moves (the motion and its yaw are applied) when the network's moving probability is above this",
               Range::between(0.0, 1.0))
        .field("recentre_min_m", &LearnedParams::recentre_min_m, "m",
               "in a frame called static, a recentre (and an m2track-lite refine) shorter than this is not applied: the box is taken to be on the object already", Range::between(0.0, 100.0))
        .field("recentre_min_moving_m", &LearnedParams::recentre_min_moving_m, "m",
               "recentre_min_m in a frame whose motion is applied (a moving box lags behind its object, so shorter recentres are real)",
               Range::between(0.0, 100.0))
        .field("min_template_points", &LearnedParams::min_template_points, "",
               "fewer previous-frame points above the ground inside the reference box (no evidence of the target): the box holds "
               "still without the network",
               Range::between(0, 65536))
        .field("keep_moving_threshold", &LearnedParams::keep_moving_threshold, "",
               "moving_threshold in a frame right after one called moving (hysteresis): a moving target stays moving through frames of "
               "weaker evidence, a standing one still needs moving_threshold to start",
               Range::between(0.0, 1.0));
    start_gate_fields(s, &LearnedParams::settle_frames, &LearnedParams::start_max_m);
    return s;
  }();
  return schema;
}

namespace {

// A learned tracker's spec: its parameters are read here, the tracker is made in the module.
void add_learned(Registry& registry, ModelKind kind, std::string summary) {
  const params::Schema<LearnedParams>& schema = learned_params_schema();
  TrackerSpec s;
  s.name = model_name(kind);
  s.summary = std::move(summary);
  s.describe = [&schema] { return schema.describe(LearnedParams{}); };
  s.normalise = [&schema](const nlohmann::json& j, const std::string& file) { return schema.to_json(schema.read(j, file)); };
  s.make = [&schema, kind](const nlohmann::json& j, const std::string& file) {
    return make_learned_tracker(kind, schema.read(j, file));
  };
  s.file_params = {"weights"};
  registry.add(std::move(s));
}

}  // namespace

void register_learned_trackers(Registry& registry) {
  add_learned(registry, ModelKind::p2p_lite,
              "learned (libtorch): P2P-style PointNet over both frames' crops giving the recentre, the motion and a moving / static decision; "
              "weights file: parameter `weights`; shipped: results/weights/p2p-lite/weights.pt (trained on raw points), "
              "results/weights/p2p-lite-cues/weights.pt (with cues)");
  add_learned(registry, ModelKind::m2track_lite,
              "learned (libtorch): M2Track-style segmentation, recentre, motion + state, second-stage refinement; "
              "weights file: parameter `weights`; shipped: results/weights/m2track-lite/weights.pt (trained on raw points), "
              "results/weights/m2track-lite-cues/weights.pt (with cues)");
}

}  // namespace sot::trackers::learned

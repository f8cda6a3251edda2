#pragma once
// The learned trackers p2p-lite and m2track-lite (README.md here): their parameters, their
// registration and the network's raw outputs. No torch here: the networks live in the module
// libsotbench_learned.so (module_api.hpp), loaded when a learned tracker is first made or a
// function below first called. Registered by register_learned_trackers() (builtin.cpp) when the
// build has libtorch (SOTBENCH_HAVE_TORCH).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "src/core/params.hpp"
#include "src/trackers/learned/pair_input.hpp"
#include "src/trackers/registry.hpp"

namespace sot::trackers::learned {

struct LearnedParams {
  std::string weights;         ///< weights file (README.md here); "" = the untrained network of `seed` (tests only)
  int points = 0;              ///< points sampled per frame; 0 = the number the weights were trained with (256 untrained)
  std::uint64_t seed = 0;      ///< with the tracklet and sample tokens, seeds the point draws (and the untrained weights)
  int min_points = 0;          ///< fewer current-frame points above the ground in the search region: the box holds still
  double moving_threshold = 0.95;  ///< a target not moving in the last frame moves when the network's moving probability is above this
  double recentre_min_m = 0.5;     ///< [m] in a frame called static, a shorter recentre (and refine) is not applied (the box is already on the object)
  double recentre_min_moving_m = 0.0;  ///< [m] the same in a frame whose motion is applied (a moving box lags: small recentres count)
  int min_template_points = 3;     ///< fewer previous-frame points inside the reference box (no target evidence): the box holds still
  double keep_moving_threshold = 0.5;   ///< the threshold instead right after a frame called moving (hysteresis)
  int settle_frames = 3;       ///< the start gate (src/trackers/start_gate.hpp): frames held still before it applies (0: off)
  double start_max_m = 2.0;    ///< [m] the start gate's longest first step of a settled box
};
const params::Schema<LearnedParams>& learned_params_schema();

/// A learned tracker. init() keeps the first frame's points; track() crops the previous and the
/// current frame around the reference box (above the ground), runs the network, and moves the
/// reference box as pair_input.hpp's compose_motion says: onto the previous frame's object
/// (recentre), then by the motion when the network calls the target moving (yaw turns only then;
/// z and the size never change). A region without points is an input the network is trained on
/// (its learned answer); with `min_points` > 0, fewer points hold the box still without the
/// network. Never NaN: a non-finite output holds the box still too. One torch thread.
std::unique_ptr<Tracker> make_learned_tracker(ModelKind kind, const LearnedParams& params);

/// Adds p2p-lite and m2track-lite to `registry` (without loading the module).
void register_learned_trackers(Registry& registry);

/// The outputs of a batch of pairs (pair_input.hpp; `rows` = batch x 2N x kPointChannels,
/// `context` = batch x kContextChannels) through the network of a weights file ("" = untrained
/// of `seed`), on one torch thread: the composed motion (batch x 4: dx, dy, dz, dyaw; pair_input.hpp's
/// compose_motion with the moving decision at probability 0.5 and no recentre_min_m: the network's
/// own answer, not the tracker's defaults), the moving probability (batch) and, for m2track-lite,
/// the target probability per row (batch x 2N). For tests and benchmarks.
struct Prediction {
  std::vector<float> motion, target_probability, moving_probability;
};
Prediction predict(ModelKind kind, const std::string& weights, std::uint64_t seed, const std::vector<float>& rows,
                   const std::vector<float>& context, int batch);

/// Deletes the process-wide cache of loaded weights (tests that rewrite a weights file).
void clear_weights_cache();

}  // namespace sot::trackers::learned

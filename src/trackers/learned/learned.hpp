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
  int min_points = 1;          ///< fewer current-frame points in the search region: the motion prior is used
};
const params::Schema<LearnedParams>& learned_params_schema();

/// A learned tracker. init() keeps the first frame's points; track() crops the previous and the
/// current frame around the reference box, runs the network, and moves the reference box by the
/// predicted motion (size fixed). On an empty crop it falls back to the motion prior: the
/// reference box moved by the last motion the tracker predicted (zero at first). Never NaN: a
/// non-finite network output also falls back. Inference runs on one torch thread.
std::unique_ptr<Tracker> make_learned_tracker(ModelKind kind, const LearnedParams& params);

/// Adds p2p-lite and m2track-lite to `registry` (without loading the module).
void register_learned_trackers(Registry& registry);

/// The raw outputs of a batch of pair rows (pair_input.hpp; `rows` = batch x 2N x 5, `wlh` =
/// batch x 3) through the network of a weights file ("" = untrained of `seed`), on one torch
/// thread: motion (batch x 4) and, for m2track-lite, the target probability per row (batch x 2N)
/// and the moving probability (batch). For tests and benchmarks.
struct Prediction {
  std::vector<float> motion, target_probability, moving_probability;
};
Prediction predict(ModelKind kind, const std::string& weights, std::uint64_t seed, const std::vector<float>& rows,
                   const std::vector<float>& wlh, int batch);

/// Deletes the process-wide cache of loaded weights (tests that rewrite a weights file).
void clear_weights_cache();

}  // namespace sot::trackers::learned

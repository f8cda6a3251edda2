#pragma once
// The training's table of functions in the learned trackers' module (libsotbench_learned.so,
// src/core/modules.hpp): the training needs libtorch, so it lives in the module beside the networks
// it trains, behind its own exported symbol (training_entry.cpp); train() of train.hpp calls
// through it (module.cpp). No torch in this header.
#include <string>

#include "src/trackers/learned/module_api.hpp"
#include "src/training/train.hpp"

namespace sot::training {

struct TrainingApi {
  /// Changed with any change of this table, so a module of an older build is refused.
  static constexpr int kVersion = 1;
  int version = kVersion;
  TrainResult (*train)(const TrainConfig& config, const std::string& config_file, const TrainOptions& options) = nullptr;
};

/// The table's exported symbol in the module: extern "C" const TrainingApi* sotbench_training_api().
inline constexpr const char* kTrainingEntry = "sotbench_training_api";

/// The module's table, loading the module on first use. InputError naming the file when it is
/// missing, cannot be loaded or is of another build.
const TrainingApi& training_api();

/// The module's own definition (train.cpp).
namespace module_side {
TrainResult train(const TrainConfig& config, const std::string& config_file, const TrainOptions& options);
}  // namespace module_side

}  // namespace sot::training

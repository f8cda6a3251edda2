// The training library's side of the module: loading the training's table, and train().
#include "src/training/training_api.hpp"

#include "src/core/modules.hpp"

namespace sot::training {

const TrainingApi& training_api() {
  static const TrainingApi& api = modules::table<TrainingApi>(trackers::learned::kModuleName, kTrainingEntry, "training table");
  return api;
}

TrainResult train(const TrainConfig& config, const std::string& config_file, const TrainOptions& options) {
  return training_api().train(config, config_file, options);
}

}  // namespace sot::training

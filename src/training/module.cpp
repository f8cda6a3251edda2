// The training library's side of the module: loading the training's table, and train().
#include "src/training/training_api.hpp"

#include "src/core/error.hpp"
#include "src/core/modules.hpp"

namespace sot::training {

const TrainingApi& training_api() {
  static const TrainingApi* api = [] {
    using Entry = const TrainingApi* (*)();
    const char* module = trackers::learned::kModuleName;
    const auto entry = reinterpret_cast<Entry>(modules::symbol(module, kTrainingEntry));
    const TrainingApi* a = entry();
    if (a == nullptr || a->version != TrainingApi::kVersion) {
      throw InputError(modules::file(module), kTrainingEntry,
                       "the module is of another sotbench build (training table version " +
                           std::to_string(a == nullptr ? 0 : a->version) + ", this program's " +
                           std::to_string(TrainingApi::kVersion) + "): rebuild");
    }
    return a;
  }();
  return *api;
}

TrainResult train(const TrainConfig& config, const std::string& config_file, const TrainOptions& options) {
  return training_api().train(config, config_file, options);
}

}  // namespace sot::training

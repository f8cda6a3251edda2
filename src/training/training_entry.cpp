// The training's exported symbol in the learned trackers' module (training_api.hpp).
#include "src/training/training_api.hpp"

extern "C" __attribute__((visibility("default"))) const sot::training::TrainingApi* sotbench_training_api() {
  static const sot::training::TrainingApi api = [] {
    sot::training::TrainingApi a;
    a.train = &sot::training::module_side::train;
    return a;
  }();
  return &api;
}

// The learned trackers' module's one exported symbol (module_api.hpp).
#include "src/trackers/learned/module_api.hpp"

extern "C" __attribute__((visibility("default"))) const sot::trackers::learned::ModuleApi* sotbench_learned_api() {
  namespace side = sot::trackers::learned::module_side;
  static const sot::trackers::learned::ModuleApi api = [] {
    sot::trackers::learned::ModuleApi a;
    a.make_tracker = &side::make_tracker;
    a.predict = &side::predict;
    a.clear_weights_cache = &side::clear_weights_cache;
    return a;
  }();
  return &api;
}

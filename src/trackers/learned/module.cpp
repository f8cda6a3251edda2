// The tracker library's side of the learned trackers' module: loading it, and the public functions
// of learned.hpp, which call into it.
#include "src/trackers/learned/module_api.hpp"

#include "src/core/modules.hpp"

namespace sot::trackers::learned {

const ModuleApi& module_api() {
  static const ModuleApi& api = modules::table<ModuleApi>(kModuleName, kModuleEntry, "table");
  return api;
}

std::unique_ptr<Tracker> make_learned_tracker(ModelKind kind, const LearnedParams& params) {
  return module_api().make_tracker(kind, params);
}

Prediction predict(ModelKind kind, const std::string& weights, std::uint64_t seed, const std::vector<float>& rows,
                   const std::vector<float>& context, int batch) {
  return module_api().predict(kind, weights, seed, rows, context, batch);
}

void clear_weights_cache() { module_api().clear_weights_cache(); }

}  // namespace sot::trackers::learned

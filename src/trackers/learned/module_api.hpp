#pragma once
// The learned trackers' module, libsotbench_learned.so (src/core/modules.hpp says why it is one and
// where it is looked for): everything that needs libtorch, reached through one table of functions.
// The public functions of learned.hpp and train.hpp call through it (module.cpp, in the tracker
// library); the module defines them in namespace `module_side` (inference.cpp, train.cpp) and
// exports only the table (module_entry.cpp). No torch in this header.
#include <memory>
#include <string>
#include <vector>

#include "src/trackers/learned/learned.hpp"
#include "src/trackers/learned/train.hpp"

namespace sot::trackers::learned {

struct ModuleApi {
  /// Changed with any change of this table, so a module of an older build is refused.
  static constexpr int kVersion = 2;
  int version = kVersion;
  std::unique_ptr<Tracker> (*make_tracker)(ModelKind kind, const LearnedParams& params) = nullptr;
  Prediction (*predict)(ModelKind kind, const std::string& weights, std::uint64_t seed, const std::vector<float>& rows,
                        const std::vector<float>& context, int batch) = nullptr;
  void (*clear_weights_cache)() = nullptr;
  TrainResult (*train)(const TrainConfig& config, const std::string& config_file, const TrainOptions& options) = nullptr;
};

inline constexpr const char* kModuleName = "sotbench_learned";
/// The module's one exported symbol: extern "C" const ModuleApi* sotbench_learned_api().
inline constexpr const char* kModuleEntry = "sotbench_learned_api";

/// The module's table, loading the module on first use. InputError naming the file when it is
/// missing, cannot be loaded or is of another build.
const ModuleApi& module_api();

/// The module's own definitions of the table's functions.
namespace module_side {
std::unique_ptr<Tracker> make_tracker(ModelKind kind, const LearnedParams& params);
Prediction predict(ModelKind kind, const std::string& weights, std::uint64_t seed, const std::vector<float>& rows,
                   const std::vector<float>& context, int batch);
void clear_weights_cache();
TrainResult train(const TrainConfig& config, const std::string& config_file, const TrainOptions& options);
}  // namespace module_side

}  // namespace sot::trackers::learned

#pragma once
// The learned trackers' module, libsotbench_learned.so (src/core/modules.hpp says why it is one and
// where it is looked for): everything that needs libtorch, reached through one table of functions.
// The public functions of learned.hpp call through it (module.cpp, in the tracker library); the
// module defines them in namespace `module_side` (inference.cpp) and exports only the table
// (module_entry.cpp). The same module holds the training, with its own table
// (src/training/training_api.hpp). No torch in this header.
#include <memory>
#include <string>
#include <vector>

#include "src/trackers/learned/learned.hpp"

namespace sot::trackers::learned {

struct ModuleApi {
  /// Changed with any change of this table, so a module of an older build is refused.
  static constexpr int kVersion = 3;
  int version = kVersion;
  std::unique_ptr<Tracker> (*make_tracker)(ModelKind kind, const LearnedParams& params) = nullptr;
  Prediction (*predict)(ModelKind kind, const std::string& weights, std::uint64_t seed, const std::vector<float>& rows,
                        const std::vector<float>& context, int batch) = nullptr;
  void (*clear_weights_cache)() = nullptr;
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
}  // namespace module_side

}  // namespace sot::trackers::learned

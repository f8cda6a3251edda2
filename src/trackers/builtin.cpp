// The trackers shipped with sotbench: one line each (src/trackers/registry.hpp says how to add one).
#include "src/trackers/registry.hpp"

#if SOTBENCH_HAVE_TORCH
#include "src/trackers/learned/learned.hpp"
#endif

namespace sot::trackers {

void register_builtin_trackers() {
  static const bool once = [] {
    [[maybe_unused]] Registry& registry = trackers::registry();
    // registry.add<KalmanTracker>("kalman", "...", kalman_params_schema(), /*uses_points=*/false);
#if SOTBENCH_HAVE_TORCH
    learned::register_learned_trackers(registry);  // p2p-lite, m2track-lite
#endif
    return true;
  }();
  (void)once;
}

std::string learned_trackers_status() {
#if SOTBENCH_HAVE_TORCH
  return "";
#else
  return std::string("p2p-lite and m2track-lite are not available: ") + SOTBENCH_TORCH_MISSING_REASON;
#endif
}

}  // namespace sot::trackers

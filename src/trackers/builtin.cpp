// The trackers shipped with sotbench: one line each (src/trackers/registry.hpp says how to add one).
#include "src/trackers/external/external_tracker.hpp"
#include "src/trackers/registry.hpp"
#include "src/trackers/replay/replay_tracker.hpp"

namespace sot::trackers {

void register_builtin_trackers() {
  static const bool once = [] {
    Registry& registry = trackers::registry();
    // registry.add<KalmanTracker>("kalman", "...", kalman_params_schema(), /*uses_points=*/false);
    registry.add<ExternalTracker>("external", "a separate program over stdin/stdout (src/trackers/external/PROTOCOL-external.md)",
                                  external_params_schema());
    registry.add<ReplayTracker>("replay", "plays back a predictions file (records, JSONL or CSV)", replay_params_schema(),
                                /*uses_points=*/false);
    return true;
  }();
  (void)once;
}

}  // namespace sot::trackers

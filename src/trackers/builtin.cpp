// The trackers shipped with sotbench: one line each (src/trackers/registry.hpp says how to add one).
#include "src/trackers/external/external_tracker.hpp"
#include "src/trackers/kalman/kalman_tracker.hpp"
#include "src/trackers/m2track_style/m2track_style.hpp"
#include "src/trackers/p2p_style/p2p_style.hpp"
#include "src/trackers/registry.hpp"
#include "src/trackers/replay/replay_tracker.hpp"

#if SOTBENCH_HAVE_TORCH
#include "src/trackers/learned/learned.hpp"
#endif

namespace sot::trackers {

void register_builtin_trackers() {
  static const bool once = [] {
    Registry& registry = trackers::registry();
    registry.add<KalmanTracker>("kalman", "constant-velocity Kalman filter over the reference boxes, no points: the floor",
                                kalman_params_schema(), /*uses_points=*/false);
    registry.add<P2PStyleTracker>("p2p-style", "P2P re-created without learning: bird's-eye template correlation between frames (not the trained P2P)", p2p_style_params_schema());
    registry.add<M2TrackStyleTracker>("m2track-style", "motion-centric, learning-free M2Track re-creation: robust 4-DOF registration of the target between frames, static/moving state, box refinement", m2track_params_schema());
    // Never in the track cache: the client program can change behind it.
    TrackerSpec& external = registry.add<ExternalTracker>(
        "external", "a separate program over stdin/stdout (src/trackers/external/PROTOCOL-external.md)", external_params_schema());
    external.cacheable = false;
    external.output_params = {"stderr_log"};
    registry.add<ReplayTracker>("replay", "plays back a predictions file (records, JSONL or CSV)", replay_params_schema(),
                                /*uses_points=*/false).file_params = {"predictions"};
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

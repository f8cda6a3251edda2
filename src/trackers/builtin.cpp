// The trackers shipped with sotbench: one line each (src/trackers/registry.hpp says how to add one).
#include "src/trackers/registry.hpp"

#include "src/trackers/m2track_style/m2track_style.hpp"

namespace sot::trackers {

void register_builtin_trackers() {
  static const bool once = [] {
    [[maybe_unused]] Registry& registry = trackers::registry();
    // registry.add<KalmanTracker>("kalman", "...", kalman_params_schema(), /*uses_points=*/false);
    registry.add<M2TrackStyleTracker>("m2track-style", "motion-centric, learning-free M2Track re-creation: robust 4-DOF registration of the target between frames, static/moving state, box refinement", m2track_params_schema());
    return true;
  }();
  (void)once;
}

}  // namespace sot::trackers

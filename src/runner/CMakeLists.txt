# The experiment runner: trackers over tracklets (track_tracklet.hpp is the inner loop), with cues,
# in parallel, written as records and evaluated (src/runner/README.md).
add_library(sotbench_runner track_tracklet.cpp)
target_link_libraries(sotbench_runner
  PUBLIC sotbench_core sotbench_contracts sotbench_nuscenes sotbench_cues sotbench_trackers
  PRIVATE sotbench_warnings)

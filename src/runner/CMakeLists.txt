# The experiment runner: trackers over tracklets (steps.hpp: frames_of -> with_cues -> track), with cues,
# in parallel, written as records into a run folder (src/runner/README.md). It does not evaluate:
# the app composes the runner and the engine.
add_library(sotbench_runner steps.cpp experiment_config.cpp run_folder.cpp run_experiment.cpp keyframe_cache.cpp track_cache.cpp)
target_link_libraries(sotbench_runner
  PUBLIC sotbench_core sotbench_contracts sotbench_masks sotbench_cues sotbench_trackers
  PRIVATE TBB::tbb sotbench_warnings)

# The program's services: what the commands of src/cli and the Python module of src/python share
# (the dataset options and the one scene selection, the output guard, the parallel keyframe pass,
# the one path from records to reports, the commands `run` and `eval` as functions). It composes
# every library of the data flow and knows no command line.
add_library(sotbench_app STATIC dataset_options.cpp options.cpp cue_pass.cpp eval_summary.cpp run_evaluation.cpp
  run_command.cpp slurm.cpp eval_command.cpp fidelity.cpp scoring.cpp cache_note.cpp progress_line.cpp)
target_link_libraries(sotbench_app PUBLIC
  sotbench_core sotbench_masks sotbench_contracts sotbench_nuscenes sotbench_synth sotbench_cues sotbench_trackers sotbench_runner sotbench_eval
  TBB::tbb PRIVATE sotbench_warnings)
if(TARGET sotbench_training)
  target_link_libraries(sotbench_app PUBLIC sotbench_training)
endif()

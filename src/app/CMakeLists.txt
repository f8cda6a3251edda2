# The `sotbench` program: one cmd_*.cpp per subcommand, each registering itself, over the library
# sotbench_app (what the commands share, and the commands `run` and `eval` as functions, which the
# Python module of src/python calls too). It composes every library (the last folder of the data
# flow before src/python).
add_library(sotbench_app STATIC dataset_options.cpp options.cpp cue_pass.cpp eval_summary.cpp run_evaluation.cpp
  run_command.cpp eval_command.cpp scoring.cpp cache_note.cpp progress_line.cpp)
target_link_libraries(sotbench_app PUBLIC
  sotbench_core sotbench_masks sotbench_contracts sotbench_nuscenes sotbench_synth sotbench_cues sotbench_trackers sotbench_runner sotbench_eval
  CLI11::CLI11 TBB::tbb PRIVATE sotbench_warnings)

file(GLOB SOTBENCH_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(sotbench main.cpp command.cpp ${SOTBENCH_COMMAND_SOURCES})
target_link_libraries(sotbench PRIVATE sotbench_app sotbench_warnings)
if(TARGET sotbench_training)
  target_link_libraries(sotbench_app PUBLIC sotbench_training)
endif()
if(TARGET sotbench_learned)
  add_dependencies(sotbench sotbench_learned)  # the learned trackers, loaded when used (src/core/modules.hpp)
endif()

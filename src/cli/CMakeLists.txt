# The `sotbench` program: one cmd_*.cpp per subcommand, listed explicitly (command.cpp), over the
# services of src/app. The options the commands share are cli_options.cpp.
add_executable(sotbench main.cpp command.cpp cli_options.cpp
  cmd_cache.cpp cmd_config.cpp cmd_cue_quality.cpp cmd_cues.cpp cmd_eval.cpp cmd_generate.cpp cmd_info.cpp cmd_merge.cpp
  cmd_plan.cpp cmd_render_cues.cpp cmd_render_tracklets.cpp cmd_run.cpp cmd_slurm.cpp cmd_stats.cpp cmd_trackers.cpp cmd_tracklets.cpp
  cmd_train.cpp)
target_link_libraries(sotbench PRIVATE sotbench_app CLI11::CLI11 sotbench_warnings)
if(TARGET sotbench_learned)
  add_dependencies(sotbench sotbench_learned)  # the learned trackers, loaded when used (src/core/modules.hpp)
endif()

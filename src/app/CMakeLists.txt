# The `sotbench` program: one cmd_*.cpp per subcommand, each registering itself.
file(GLOB SOTBENCH_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(sotbench main.cpp command.cpp dataset_options.cpp options.cpp ${SOTBENCH_COMMAND_SOURCES})
target_link_libraries(sotbench PRIVATE sotbench_core CLI11::CLI11 sotbench_warnings)
foreach(lib sotbench_nuscenes sotbench_eval sotbench_masks sotbench_synth sotbench_cues sotbench_trackers)
  if(TARGET ${lib})
    target_link_libraries(sotbench PRIVATE ${lib})
  endif()
endforeach()

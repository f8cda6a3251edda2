# Plug-in trackers: the contract (tracker.hpp), the registry (registry.hpp) and one folder per
# shipped tracker, registered in builtin.cpp.
add_library(sotbench_trackers registry.cpp builtin.cpp
  kalman/kalman_tracker.cpp
  p2p_style/bev_match.cpp p2p_style/p2p_style.cpp
  m2track_style/params.cpp m2track_style/voxel_index.cpp m2track_style/registration.cpp m2track_style/m2track_style.cpp
  external/child_process.cpp external/external_params.cpp external/external_tracker.cpp
  replay/replay_tracker.cpp)
target_link_libraries(sotbench_trackers
  PUBLIC sotbench_core sotbench_contracts
  PRIVATE ${OpenCV_LIBS} sotbench_warnings)
# Unity batches by group: the learned trackers' libtorch sources share one translation unit (their
# headers take most of its time), the rest another (learned/CMakeLists.txt names its groups).
get_target_property(SOTBENCH_TRACKER_SOURCES sotbench_trackers SOURCES)
set_source_files_properties(${SOTBENCH_TRACKER_SOURCES} PROPERTIES UNITY_GROUP trackers)
set_target_properties(sotbench_trackers PROPERTIES UNITY_BUILD_MODE GROUP)
# The learned trackers and their training (libtorch): sources of this library when libtorch is found.
add_subdirectory(learned)

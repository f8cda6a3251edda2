# Plug-in trackers: the contract (tracker.hpp), the registry (registry.hpp) and one folder per
# shipped tracker, registered in builtin.cpp.
add_library(sotbench_trackers registry.cpp builtin.cpp
  kalman/kalman_tracker.cpp
  p2p_style/bev_match.cpp p2p_style/p2p_style.cpp)
target_link_libraries(sotbench_trackers
  PUBLIC sotbench_core sotbench_contracts
  PRIVATE ${OpenCV_LIBS} sotbench_warnings)

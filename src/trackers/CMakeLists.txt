# Plug-in trackers: the contract (tracker.hpp), the registry (registry.hpp) and one folder per
# shipped tracker, registered in builtin.cpp.
add_library(sotbench_trackers registry.cpp builtin.cpp)
target_link_libraries(sotbench_trackers
  PUBLIC sotbench_core sotbench_contracts
  PRIVATE ${OpenCV_LIBS} sotbench_warnings)
# The learned trackers and their training (libtorch): sources of this library when libtorch is found.
add_subdirectory(learned)

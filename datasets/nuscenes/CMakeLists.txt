# nuScenes devkit-format tables (reader, writer), the opened dataset and the SOT tracklets.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sotbench_nuscenes ${sources})
target_link_libraries(sotbench_nuscenes
  PUBLIC sotbench_core nlohmann_json::nlohmann_json
  PRIVATE simdjson::simdjson TBB::tbb sotbench_warnings)

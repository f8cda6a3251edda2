# nuScenes devkit-format tables (reader, writer), the opened dataset, its one keyframe builder and
# the SOT tracklets.
add_library(sotbench_nuscenes dataset.cpp dataset_contract.cpp frames.cpp json_chunks.cpp json_values.cpp json_writer.cpp keyframes.cpp
  protocol_data.cpp tables_checks.cpp tables_io.cpp tables_links.cpp tables_parse.cpp
  tables_write.cpp tracklets.cpp)
target_link_libraries(sotbench_nuscenes
  PUBLIC sotbench_core sotbench_contracts sotbench_masks nlohmann_json::nlohmann_json
  PRIVATE simdjson::simdjson TBB::tbb sotbench_warnings)


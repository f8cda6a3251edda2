# nuScenes devkit-format tables (reader, writer), the opened dataset, its one keyframe builder and
# the SOT tracklets.
add_library(sotbench_nuscenes dataset.cpp dataset_contract.cpp frames.cpp json_chunks.cpp json_values.cpp json_writer.cpp keyframes.cpp
  protocol_data.cpp tables_checks.cpp tables_io.cpp tables_links.cpp tables_parse.cpp
  tables_write.cpp tracklets.cpp)
target_link_libraries(sotbench_nuscenes
  PUBLIC sotbench_core sotbench_contracts sotbench_masks nlohmann_json::nlohmann_json
  PRIVATE simdjson::simdjson TBB::tbb sotbench_warnings)

# Embed the protocol data (splits, taxonomy) so the binary needs no files at run time.
file(READ ${SOTBENCH_ROOT}/configs/nuscenes_splits.json SPLITS_JSON)
file(READ ${SOTBENCH_ROOT}/configs/nuscenes_taxonomy.json TAXONOMY_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${SOTBENCH_ROOT}/configs/nuscenes_splits.json ${SOTBENCH_ROOT}/configs/nuscenes_taxonomy.json)
configure_file(protocol_data_embedded.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/datasets/nuscenes/protocol_data_embedded.hpp @ONLY)
target_include_directories(sotbench_nuscenes PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# Stage contracts: the protocol's names, the dataset contract, the dataset-independent Frame a tracker sees, and the tracker's per-frame
# records with their JSON-lines / CSV codec (src/contracts/README.md).
add_library(sotbench_contracts protocol.cpp frame.cpp dataset.cpp camera_model.cpp eval_settings.cpp records.cpp records_jsonl.cpp records_csv.cpp)
target_link_libraries(sotbench_contracts
  PUBLIC sotbench_core
  PRIVATE simdjson::simdjson sotbench_warnings)

# Embed the protocol data (taxonomy, splits) so the binary needs no files at run time.
file(READ ${SOTBENCH_ROOT}/configs/nuscenes_splits.json SPLITS_JSON)
file(READ ${SOTBENCH_ROOT}/configs/nuscenes_taxonomy.json TAXONOMY_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${SOTBENCH_ROOT}/configs/nuscenes_splits.json ${SOTBENCH_ROOT}/configs/nuscenes_taxonomy.json)
configure_file(protocol_embedded.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/src/contracts/protocol_embedded.hpp @ONLY)
target_include_directories(sotbench_contracts PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

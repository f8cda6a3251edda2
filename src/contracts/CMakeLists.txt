# Stage contracts: the dataset contract, the dataset-independent Frame a tracker sees, and the tracker's per-frame
# records with their JSON-lines / CSV codec (src/contracts/README.md).
add_library(sotbench_contracts frame.cpp dataset.cpp camera_model.cpp eval_settings.cpp records.cpp records_jsonl.cpp records_csv.cpp)
target_link_libraries(sotbench_contracts
  PUBLIC sotbench_core
  PRIVATE simdjson::simdjson sotbench_warnings)

# The OPE evaluation engine: overlap/error, Success/Precision, breakdowns, reports.
add_library(sotbench_eval breakdowns.cpp difficulty.cpp drift.cpp evaluate.cpp floors.cpp
  ground_truth.cpp ope_metrics.cpp overlap.cpp paper_reference.cpp report_data.cpp report_drift.cpp
  report_files.cpp report_model.cpp report_plots.cpp report_text.cpp tracklet_adapter.cpp
  tracklet_pick.cpp tracklet_picture.cpp)
target_link_libraries(sotbench_eval
  PUBLIC sotbench_core sotbench_contracts
  PRIVATE Boost::boost ${OpenCV_LIBS} nlohmann_json::nlohmann_json simdjson::simdjson TBB::tbb sotbench_warnings)
target_include_directories(sotbench_eval PRIVATE ${OpenCV_INCLUDE_DIRS})

# The paper's numbers (configs/paper_tables.json, the `--reference paper` source) are embedded in
# the binary so it runs from any directory.
file(READ ${SOTBENCH_ROOT}/configs/paper_tables.json PAPER_TABLES_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SOTBENCH_ROOT}/configs/paper_tables.json)
configure_file(paper_tables_embedded.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/eval/paper_tables_embedded.hpp @ONLY)
target_include_directories(sotbench_eval PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

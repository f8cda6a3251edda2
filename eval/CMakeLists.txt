# The OPE evaluation engine: overlap/error, Success/Precision, breakdowns, reports.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sotbench_eval ${sources})
target_link_libraries(sotbench_eval
  PUBLIC sotbench_core sotbench_contracts sotbench_nuscenes
  PRIVATE Boost::boost ${OpenCV_LIBS} nlohmann_json::nlohmann_json simdjson::simdjson TBB::tbb sotbench_warnings)
target_include_directories(sotbench_eval PRIVATE ${OpenCV_INCLUDE_DIRS})

# The paper's numbers (configs/paper_tables.json, the `--reference paper` source) are embedded in
# the binary so it runs from any directory.
file(READ ${SOTBENCH_ROOT}/configs/paper_tables.json PAPER_TABLES_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SOTBENCH_ROOT}/configs/paper_tables.json)
configure_file(paper_tables_embedded.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/eval/paper_tables_embedded.hpp @ONLY)
target_include_directories(sotbench_eval PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

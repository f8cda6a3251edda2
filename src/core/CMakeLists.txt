# Geometry core, the one error type (and its message helpers), atomic files and staged output folders,
# interrupt cleanup, and the one JSON parameter reader.
add_library(sotbench_core error.cpp error_text.cpp token.cpp transform.cpp box.cpp point_cloud.cpp atomic_file.cpp
  interrupt_cleanup.cpp staged_folder.cpp params.cpp)
target_include_directories(sotbench_core PUBLIC ${SOTBENCH_ROOT})
target_link_libraries(sotbench_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE sotbench_warnings)

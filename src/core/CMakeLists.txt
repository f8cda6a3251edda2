# Geometry core, the one error type, atomic files and the one JSON parameter reader.
add_library(sotbench_core error.cpp token.cpp transform.cpp box.cpp point_cloud.cpp atomic_file.cpp params.cpp)
target_include_directories(sotbench_core PUBLIC ${SOTBENCH_ROOT})
target_link_libraries(sotbench_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE sotbench_warnings)

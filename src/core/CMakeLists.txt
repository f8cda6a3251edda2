add_library(sotbench_core error.cpp error_text.cpp token.cpp transform.cpp box.cpp point_cloud.cpp atomic_file.cpp
  interrupt_cleanup.cpp staged_folder.cpp)
target_include_directories(sotbench_core PUBLIC ${SOTBENCH_ROOT})
target_link_libraries(sotbench_core PUBLIC Eigen3::Eigen PRIVATE sotbench_warnings)

# Geometry core, the one error type (and its message helpers), atomic files and staged output folders,
# interrupt cleanup, the one JSON parameter reader, the loader of the program's modules, the one
# cache module (content hash, program identity, the entry-file header, the folder probe and
# write-fault count) both caches use; the zip integrity check of the files torch writes; the one PNG
# encoder of the pictures sotbench writes (png.hpp); the safe reader of np.save'd dicts (npy_dict.hpp).
add_library(sotbench_core error.cpp error_text.cpp token.cpp transform.cpp box.cpp point_cloud.cpp atomic_file.cpp
  interrupt_cleanup.cpp staged_folder.cpp params.cpp modules.cpp content_hash.cpp program_identity.cpp cache.cpp zip_checksums.cpp png.cpp npy_dict.cpp)
target_include_directories(sotbench_core PUBLIC ${SOTBENCH_ROOT} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(sotbench_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json ${OpenCV_LIBS} PRIVATE ${CMAKE_DL_LIBS} ZLIB::ZLIB sotbench_warnings)
# Where the modules are built, and which (top-level CMakeLists.txt): modules.hpp.
list(JOIN SOTBENCH_MODULES "," SOTBENCH_MODULES_TEXT)
set_source_files_properties(modules.cpp PROPERTIES COMPILE_DEFINITIONS
  "SOTBENCH_MODULE_DIR=\"${SOTBENCH_MODULE_DIR}\";SOTBENCH_MODULES=\"${SOTBENCH_MODULES_TEXT}\"")

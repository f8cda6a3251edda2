# The learned trackers p2p-lite and m2track-lite (README.md here), when libtorch is found
# (SOTBENCH_HAVE_TORCH, top-level CMakeLists.txt). Two parts:
# - in sotbench_trackers, without torch: the inputs, the parameters and the registration, and the
#   calls into the module (module.cpp);
# - the module libsotbench_learned.so (src/core/modules.hpp): the networks and inference, the only
#   tracker sources that include torch, loaded when first used. It links its own copy of the
#   static libraries it needs and exports one symbol (module_api.hpp). src/training adds the
#   training to it, behind a second symbol.
if(SOTBENCH_HAVE_TORCH)
  target_sources(sotbench_trackers PRIVATE pair_input.cpp params.cpp module.cpp)
  set_source_files_properties(pair_input.cpp params.cpp module.cpp
    DIRECTORY .. PROPERTIES UNITY_GROUP learned)
  target_compile_definitions(sotbench_trackers PUBLIC SOTBENCH_HAVE_TORCH=1)

  add_library(sotbench_learned MODULE nets.cpp inference.cpp module_entry.cpp)
  target_link_libraries(sotbench_learned PRIVATE sotbench_trackers torch sotbench_warnings)
  set_target_properties(sotbench_learned PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${SOTBENCH_MODULE_DIR}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  # Every symbol resolved at link time, none of the static libraries' exported.
  target_link_options(sotbench_learned PRIVATE -Wl,--no-undefined -Wl,--exclude-libs,ALL)
else()
  target_compile_definitions(sotbench_trackers PUBLIC SOTBENCH_HAVE_TORCH=0
    "SOTBENCH_TORCH_MISSING_REASON=\"${SOTBENCH_TORCH_MISSING_REASON}\"")
endif()

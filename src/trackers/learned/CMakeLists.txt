# The learned trackers p2p-lite and m2track-lite and their training (README.md here). Part of
# sotbench_trackers when libtorch is found (SOTBENCH_HAVE_TORCH, top-level CMakeLists.txt). Only
# nets.cpp, inference.cpp and train.cpp include torch; the public headers do not.
if(SOTBENCH_HAVE_TORCH)
  target_sources(sotbench_trackers PRIVATE
    pair_input.cpp params.cpp nets.cpp inference.cpp train.cpp loss_plot.cpp)
  set_source_files_properties(nets.cpp inference.cpp train.cpp DIRECTORY .. PROPERTIES UNITY_GROUP learned_torch)
  set_source_files_properties(pair_input.cpp params.cpp loss_plot.cpp DIRECTORY .. PROPERTIES UNITY_GROUP learned)
  target_link_libraries(sotbench_trackers PUBLIC sotbench_nuscenes sotbench_cues PRIVATE torch)
  target_compile_definitions(sotbench_trackers PUBLIC SOTBENCH_HAVE_TORCH=1)
else()
  target_compile_definitions(sotbench_trackers PUBLIC SOTBENCH_HAVE_TORCH=0
    "SOTBENCH_TORCH_MISSING_REASON=\"${SOTBENCH_TORCH_MISSING_REASON}\"")
endif()

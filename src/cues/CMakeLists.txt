# MVCP virtual cues (paper Eq. 1-6): projection of the raw scan into the cameras, mask sampling,
# pixel-space depth association, lifting back to the lidar and global frames; their export, the cue
# cache and the cues' diagnostics. The masks come from src/masks.
add_library(sotbench_cues config.cpp projection.cpp mask_runs.cpp pixel_index.cpp generator.cpp mvp_export.cpp virtual_points.cpp cache.cpp keyframe_cues.cpp
  point_stats.cpp point_stats_plot.cpp association_quality.cpp)
target_link_libraries(sotbench_cues
  PUBLIC sotbench_core sotbench_masks sotbench_contracts
  PRIVATE ${OpenCV_LIBS} sotbench_warnings)

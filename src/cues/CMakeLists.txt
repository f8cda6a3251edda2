# MVCP virtual cues (paper Eq. 1-6): projection of the raw scan into the cameras, mask sampling,
# pixel-space depth association, lifting back to the lidar and global frames; oracle masks.
add_library(sotbench_cues config.cpp projection.cpp mask_runs.cpp pixel_index.cpp generator.cpp oracle_masks.cpp mvp_export.cpp
  mask_source.cpp cache.cpp coco_masks.cpp png_masks.cpp
  point_stats.cpp point_stats_plot.cpp association_quality.cpp)
target_link_libraries(sotbench_cues
  PUBLIC sotbench_core sotbench_masks sotbench_contracts sotbench_nuscenes
  PRIVATE ${OpenCV_LIBS} ZLIB::ZLIB sotbench_warnings)  # zlib: the PNG masks checked before libpng (png_masks.cpp)

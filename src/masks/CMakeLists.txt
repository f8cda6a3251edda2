# Instance-mask files of camera images: COCO RLE codec and the per-sample_data mask file.
add_library(sotbench_masks rle.cpp mask_file.cpp)
target_link_libraries(sotbench_masks PUBLIC sotbench_core ${OpenCV_LIBS} PRIVATE sotbench_warnings)

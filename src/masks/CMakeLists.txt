# Instance-mask files of camera images: COCO RLE codec and the per-sample_data mask file; the one
# PNG encoder of the pictures sotbench writes (png.hpp).
add_library(sotbench_masks rle.cpp mask_file.cpp png.cpp)
target_link_libraries(sotbench_masks PUBLIC sotbench_core ${OpenCV_LIBS} PRIVATE sotbench_warnings)

# Instance masks of camera images: the COCO RLE codec and the per-sample_data mask file, and the sources of a keyframe's masks
# (mask files, COCO results, PNG instance images, oracle masks; mask_source.hpp). After the
# contracts: a source gives the masks of a contracts::Frame's cameras.
add_library(sotbench_masks rle.cpp mask_file.cpp mask_source.cpp coco_masks.cpp png_masks.cpp oracle_masks.cpp)
target_link_libraries(sotbench_masks
  PUBLIC sotbench_core sotbench_contracts ${OpenCV_LIBS}
  PRIVATE ZLIB::ZLIB sotbench_warnings)  # zlib: the PNG masks checked before libpng (png_masks.cpp)

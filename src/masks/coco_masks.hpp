#pragma once
// Instance masks from a COCO-style results file (detectron2 / mmdetection export), the
// `--masks coco:FILE` source. The file is the full COCO dict: `images` [{id, file_name, width,
// height}], `categories` [{id, name}] and `annotations` [{image_id, category_id, score,
// segmentation}], the results merged with their dataset's images and categories as pycocotools'
// loadRes does. A camera image is the entry whose file_name is its sample_data token, or whose
// base name is the image file's base name (nuScenes names are unique). The label of a mask is its
// category's name. A segmentation is compressed RLE ({size, counts: string}), uncompressed RLE
// ({size, counts: [ints]}) or polygons ([[x0, y0, x1, y1, ...], ...], COCO pixel-edge
// coordinates, rasterised with OpenCV fillPoly). Per image, masks come in decreasing score order
// (stable). Everything is checked on reading; src/cues/README.md ("Mask sources") lists the errors.
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "src/contracts/frame.hpp"
#include "src/core/content_hash.hpp"
#include "src/masks/mask_file.hpp"

namespace sot::masks {

struct CocoMask {
  std::string label;
  float score = 0;
  std::string counts;  ///< the mask as a COCO compressed RLE string (validated)
};

struct CocoImage {
  std::string file_name;
  int width = 0, height = 0;
  std::vector<CocoMask> masks;  ///< in decreasing score order
};

struct CocoMasks {
  std::string path;
  Hash128 content;                ///< hash of the file's bytes (the cue cache's key)
  std::vector<CocoImage> images;  ///< in file order
  std::unordered_map<std::string, std::size_t> by_name;  ///< file_name and its base name -> image

  /// The masks of one camera image: InputError naming the file and the sample_data when the file
  /// has no entry for it or the entry's size differs from the image's.
  MaskFile masks_of(const contracts::CameraView& camera) const;
};

/// Parses the text of a COCO file; `path` names it in errors (InputError: the file, the key path
/// such as "annotations[3].segmentation.counts", and the problem).
CocoMasks parse_coco_masks(std::string_view text, const std::string& path);
/// Reads and parses a file.
std::shared_ptr<const CocoMasks> read_coco_masks(const std::string& path);

/// The base name of a path ("samples/CAM_FRONT/x.jpg" -> "x.jpg").
std::string base_name(const std::string& path);

}  // namespace sot::masks

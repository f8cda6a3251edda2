#pragma once
// Instance masks of one camera image (one file per camera sample_data), the input of the MVCP
// virtual-cue generator. Masks are stored as COCO compressed RLE (column-major runs, first run
// of zeros, LEB128-like 6-bit character code of pycocotools), so files from a real segmentor
// converted with pycocotools can be read unchanged.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace sot::masks {

struct Rle {
  int height = 0, width = 0;
  std::vector<std::uint32_t> counts;  ///< alternating runs of 0s and 1s, column-major, starting with 0s
};

/// Encodes a binary mask (non-zero = set) as runs.
Rle encode(const cv::Mat1b& mask);
/// Encodes a height x width mask that is zero outside `roi`, whose top-left pixel is (x0, y0): the
/// fast path for one instance's box. Throws std::invalid_argument when the roi leaves the image.
Rle encode_roi(const cv::Mat1b& roi, int x0, int y0, int height, int width);
/// Decodes runs to a 0/1 mask of the RLE's size. Throws std::invalid_argument when the runs do not
/// add up to height * width.
cv::Mat1b decode(const Rle& rle);
/// COCO compressed string of the runs, and back (throws std::invalid_argument on a bad string).
std::string to_coco_string(const Rle& rle);
Rle from_coco_string(const std::string& counts, int height, int width);
/// Number of set pixels.
std::int64_t area(const Rle& rle);
/// Tight box [x0, y0, x1, y1] of the set pixels in pixel-edge coordinates (x1 = last column + 1),
/// all zeros for an empty mask.
std::array<float, 4> box_of(const Rle& rle);

struct MaskInstance {
  std::string label;                  ///< nuImages segmentor class (car, truck, ..., barrier)
  float score = 0.0f;                 ///< detection score 0..1
  std::array<float, 4> box_xyxy{};    ///< 2D box [x0, y0, x1, y1] in pixels
  Rle rle;
  /// Optional: the sample_annotation token of the object the mask shows, when the producer knows
  /// it (the generator's simulated segmentor, oracle masks); "" for a real segmentor's output and
  /// for false positives. Never used to make cues, only to measure them.
  std::string annotation;
};

struct MaskFile {
  std::string sample_data_token;  ///< the camera sample_data the masks belong to
  int width = 0, height = 0;      ///< image size the masks were made for
  std::vector<MaskInstance> instances;  ///< in decreasing score order
};

/// Path of a camera image's mask file relative to dataroot:
/// "samples/CAM_FRONT/x.jpg" -> "masks/CAM_FRONT/x.json".
std::string mask_path_for(const std::string& image_filename);
/// The folder of a mask set, a segmentor run on the camera images at another size than their own
/// (the generator writes one per size of its preset's output.segmentor_sizes), beside masks/:
/// "masks@800x450".
std::string mask_set_folder(int width, int height);
/// mask_path_for under that folder: "samples/CAM_FRONT/x.jpg" -> "masks@800x450/CAM_FRONT/x.json".
std::string mask_path_for(const std::string& image_filename, int set_width, int set_height);

/// Writes atomically. Reads with validation: malformed JSON, a missing field, a mask whose RLE size
/// differs from the file's image size, or counts that do not decode are InputErrors naming the
/// file, the instance and the problem.
void write_mask_file(const std::string& path, const MaskFile& masks);
MaskFile read_mask_file(const std::string& path);

/// The masks of `file` resized to width x height (nearest neighbour, as an image at a lower
/// resolution would give them); boxes scaled. The file's own size is kept when it already matches.
MaskFile resize_masks(const MaskFile& file, int width, int height);

}  // namespace sot::masks

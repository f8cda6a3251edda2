#pragma once
// One instance mask as its runs of set pixels (COCO RLE order: column-major), without decoding
// it to an image: membership of a pixel and the k-th set pixel in O(log runs).
#include <cstdint>
#include <vector>

#include "src/masks/mask_file.hpp"

namespace sot::cues {

class MaskRuns {
 public:
  MaskRuns() = default;
  /// Throws std::invalid_argument when the runs do not add up to height * width.
  explicit MaskRuns(const masks::Rle& rle);

  int width() const { return width_; }
  int height() const { return height_; }
  std::int64_t area() const { return area_; }
  bool contains(int px, int py) const;
  /// The k-th set pixel in column-major order (0 <= k < area()).
  void pixel(std::int64_t k, int& px, int& py) const;
  /// Tight bounds of the set pixels, inclusive (empty mask: x0 > x1).
  int x0() const { return x0_; }
  int x1() const { return x1_; }
  int y0() const { return y0_; }
  int y1() const { return y1_; }

 private:
  int width_ = 0, height_ = 0;
  std::int64_t area_ = 0;
  int x0_ = 1, x1_ = 0, y0_ = 1, y1_ = 0;
  std::vector<std::uint64_t> start_;  ///< linear index (x * height + y) of each run of ones
  std::vector<std::uint64_t> end_;    ///< one past its last pixel
  std::vector<std::int64_t> before_;  ///< set pixels before the run
};

}  // namespace sot::cues

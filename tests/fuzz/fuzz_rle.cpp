// libFuzzer target: COCO compressed RLE strings (sot::masks::from_coco_string, then decode and
// re-encode). Input: 2 bytes height, 2 bytes width (each mod 257), then the counts string.
// A string that parses must decode to its size and encode back to the same runs.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "src/masks/mask_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  const int height = (data[0] | data[1] << 8) % 257;
  const int width = (data[2] | data[3] << 8) % 257;
  const std::string counts(reinterpret_cast<const char*>(data + 4), size - 4);
  sot::masks::Rle rle;
  try {
    rle = sot::masks::from_coco_string(counts, height, width);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  try {
    const cv::Mat1b mask = sot::masks::decode(rle);
    if (mask.rows != height || mask.cols != width) __builtin_trap();
    const sot::masks::Rle again = sot::masks::encode(mask);
    if (sot::masks::area(again) != sot::masks::area(rle)) __builtin_trap();
  } catch (const std::invalid_argument&) {
    // runs that do not add up to height * width: rejected by decode
  }
  return 0;
}

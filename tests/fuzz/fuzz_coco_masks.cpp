// libFuzzer target: the COCO results file reader of the `--masks coco:FILE` source
// (sot::masks::parse_coco_masks: JSON, images, categories, compressed and uncompressed RLE,
// polygons). Bad input must be an InputError; a file that parses must give, for every image,
// masks that decode to the image's size.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "src/core/error.hpp"
#include "src/masks/coco_masks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  sot::masks::CocoMasks coco;
  try {
    coco = sot::masks::parse_coco_masks(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json");
  } catch (const sot::InputError&) {
    return 0;
  }
  for (const sot::masks::CocoImage& im : coco.images) {
    sot::contracts::CameraView cam;
    cam.width = im.width;
    cam.height = im.height;
    cam.image_path = im.file_name;
    const sot::masks::MaskFile file = coco.masks_of(cam);
    for (std::size_t i = 0; i < file.instances.size(); ++i) {
      const auto& rle = file.instances[i].rle;
      if (rle.width != im.width || rle.height != im.height) __builtin_trap();
      if (i > 0 && file.instances[i - 1].score < file.instances[i].score) __builtin_trap();
    }
  }
  return 0;
}

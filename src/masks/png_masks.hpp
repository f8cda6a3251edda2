#pragma once
// Instance masks from per-camera PNG instance-id images, the `--masks png:DIR` source. For a
// camera image samples/<CHANNEL>/<stem>.jpg: DIR/<CHANNEL>/<stem>.png, a single-channel 8- or
// 16-bit PNG of the image's size (0 = background, i = instance i), and its sidecar
// DIR/<CHANNEL>/<stem>.json = {"instances": [{"id": i, "label": "car", "score": 0.9}, ...]}.
// Masks come in decreasing score order (stable over the sidecar's order). A PNG cannot hold
// overlapping masks: each pixel belongs to one instance.
#include <string>
#include <string_view>

#include "src/contracts/frame.hpp"
#include "src/core/content_hash.hpp"
#include "src/masks/mask_file.hpp"

namespace sot::masks {

struct PngMaskPaths {
  std::string png, sidecar;
};
PngMaskPaths png_mask_paths(const std::string& dir, const contracts::CameraView& camera);

/// The camera's masks. InputError naming the PNG or the sidecar and the sample_data: a missing or
/// unreadable file, not a PNG, not single-channel 8/16-bit, a size other than the camera image's,
/// a pixel value the sidecar does not list, a bad sidecar (unknown key, wrong type, id given twice).
MaskFile read_png_masks(const std::string& dir, const contracts::CameraView& camera);
/// The same from the two files' bytes; the paths name them in errors.
MaskFile parse_png_masks(std::string_view png, std::string_view sidecar, const PngMaskPaths& paths,
                                const contracts::CameraView& camera);
/// Hash of the two files' bytes (the cue cache's key). Missing files: read_png_masks' errors.
Hash128 png_masks_fingerprint(const std::string& dir, const contracts::CameraView& camera);

/// Writes a camera's masks as PNG + sidecar (atomically), instance i of the file (in its order)
/// as id i + 1 (8-bit up to 255 instances, else 16-bit); where masks overlap the earlier one
/// (higher score) keeps the pixel. std::invalid_argument beyond 65,535 instances.
void write_png_masks(const std::string& dir, const contracts::CameraView& camera, const MaskFile& file);

}  // namespace sot::masks

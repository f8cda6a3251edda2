#pragma once
// Where the masks of a keyframe come from: the dataset's mask files (src/masks, one per camera
// image), a COCO-style results file (coco_masks.hpp), per-camera PNG instance-id images
// (png_masks.hpp), or oracle masks drawn from the annotated 3D boxes (an upper bound; the runner
// holds the boxes, a tracker never sees them). Optionally degraded to another resolution (the
// paper's 800x450 experiment): masks downsampled, projection with scaled intrinsics.
// Used by `sotbench cues`, `sotbench render-cues`, the cue cache and the runner.
#include <memory>
#include <string>
#include <vector>

#include "src/contracts/frame.hpp"
#include "src/masks/coco_masks.hpp"
#include "src/core/content_hash.hpp"
#include "src/masks/oracle_masks.hpp"
#include "src/masks/mask_file.hpp"

namespace sot::masks {

struct MaskSource {
  enum class Kind { files, oracle, coco, png };
  Kind kind = Kind::files;
  int width = 0, height = 0;  ///< resolution of the masks used (0: the images' own)
  std::string path;           ///< coco: the results file; png: the folder of the PNGs
  std::shared_ptr<const CocoMasks> coco;  ///< coco: the parsed file, shared by every keyframe

  /// "files", "oracle", "coco:FILE" (reads and checks the file: its InputErrors) or "png:DIR"
  /// (the --masks value; `option` names it in errors).
  static MaskSource parse(const std::string& text, const std::string& option = "--masks");
  /// Its --masks spelling.
  std::string name() const;
};

/// WIDTHxHEIGHT, each 1..9999 without leading zeros. Throws InputError naming `option`.
void parse_resolution(const std::string& text, int& width, int& height, const std::string& option = "--resolution");

/// The masks of every camera of `frame`, in frame.cameras order, at the source's resolution.
/// files: each camera's mask file must exist, name the camera's sample_data and have the image's
/// size (InputError naming the mask file and the sample_data otherwise). coco, png: the errors of
/// CocoMasks::masks_of and read_png_masks. oracle: from `boxes`.
std::vector<MaskFile> load_masks(const contracts::Frame& frame, const MaskSource& source,
                                        const std::vector<OracleBox>& boxes = {});

/// A hash of everything load_masks' result depends on, without decoding a mask: the kind and
/// resolution; files: every camera's mask file bytes; coco: the results file's bytes and each
/// camera's token and image name; png: the PNG and sidecar bytes; oracle: the boxes and labels.
Hash128 mask_fingerprint(const contracts::Frame& frame, const MaskSource& source, const std::vector<OracleBox>& boxes = {});

}  // namespace sot::masks

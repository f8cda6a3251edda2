#pragma once
// Where the masks of a keyframe come from: the dataset's mask files (src/masks, one per camera
// image), a mask set (the segmentor run on the images at a smaller size, files@WxH: the paper's
// 800x450 experiment), a COCO-style results file (coco_masks.hpp), per-camera PNG instance-id
// images (png_masks.hpp), or oracle masks drawn from the annotated 3D boxes (an upper bound; the
// runner holds the boxes, a tracker never sees them). Optionally resized down to another
// resolution (an ablation: the full-size masks downsampled, projection with scaled intrinsics).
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
  int width = 0, height = 0;  ///< resolution of the masks used (0: the images' own, or the set's)
  /// files@WxH: the mask set of that size, `masks@WxH/<CHANNEL>/<stem>.json` beside `masks/`
  /// (0: the files of `masks/`, at the images' own size).
  int set_width = 0, set_height = 0;
  std::string path;           ///< coco: the results file; png: the folder of the PNGs
  std::shared_ptr<const CocoMasks> coco;  ///< coco: the parsed file, shared by every keyframe

  /// "files", "files@WxH" (a mask set), "oracle", "coco:FILE" (reads and checks the file: its
  /// InputErrors) or "png:DIR" (the --masks value; `option` names it in errors).
  static MaskSource parse(const std::string& text, const std::string& option = "--masks");
  /// Its --masks spelling (parse(name()) is the same source).
  std::string name() const;
  bool has_set() const { return set_width > 0; }
  /// "800x450" of files@800x450 ("" without a set).
  std::string set_name() const;
  /// Sets width and height from WIDTHxHEIGHT (parse_resolution); with a mask set, a resolution
  /// larger than the set's is an InputError naming `option` (masks are resized down, never up).
  void set_resolution(const std::string& text, const std::string& option = "--resolution");
  /// The resolution the masks are used at, as the records' `resolution` variable names it:
  /// "WxH" of a resolution, else the set's "WxH", else "native" (the images' own).
  std::string resolution_name() const;
};

/// The mask file of `camera` that a files source reads: camera.mask_path, or for a mask set the
/// same file under `masks@WxH/` (camera.mask_path has the layout `<root>/masks/<CHANNEL>/<stem>.json`).
/// A missing set folder is an InputError naming it and the sets that exist.
std::string mask_file_path(const contracts::CameraView& camera, const MaskSource& source);

/// WIDTHxHEIGHT, each 1..9999 without leading zeros. Throws InputError naming `option`.
void parse_resolution(const std::string& text, int& width, int& height, const std::string& option = "--resolution");

/// The masks of every camera of `frame`, in frame.cameras order, at the source's resolution.
/// files: each camera's mask file must exist, name the camera's sample_data and have the image's
/// size, or with a set the set's size (InputError naming the mask file and the sample_data otherwise). coco, png: the errors of
/// CocoMasks::masks_of and read_png_masks. oracle: from `boxes`.
std::vector<MaskFile> load_masks(const contracts::Frame& frame, const MaskSource& source,
                                        const std::vector<OracleBox>& boxes = {});

/// A hash of everything load_masks' result depends on, without decoding a mask: the kind, set and
/// resolution; files: every camera's mask file bytes (the set's files for a set); coco: the results file's bytes and each
/// camera's token and image name; png: the PNG and sidecar bytes; oracle: the boxes and labels.
Hash128 mask_fingerprint(const contracts::Frame& frame, const MaskSource& source, const std::vector<OracleBox>& boxes = {});

}  // namespace sot::masks

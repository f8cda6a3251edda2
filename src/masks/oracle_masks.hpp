#pragma once
// Oracle instance masks from annotated 3D boxes: the upper bound of a segmentor, and the way to
// run the cue generator on data without masks (the real frame). Per camera, the filled convex
// hull of the 8 projected corners of every box whose corners all have camera depth > 0.1 m and
// whose hull touches the image; where hulls overlap, the box nearer to the sensor (range of its
// centre in the lidar frame) owns the pixel; one mask per box and camera with at least one pixel,
// in increasing range, score 1.
#include <string>
#include <vector>

#include "src/contracts/frame.hpp"
#include "src/core/box.hpp"
#include "src/masks/mask_file.hpp"

namespace sot::masks {

struct OracleBox {
  Box box;            ///< global frame
  std::string label;  ///< the mask label (the caller's taxonomy)
  std::string annotation;  ///< the box's sample_annotation token, copied into its masks ("" = none)
};

/// The oracle masks of every camera of `frame` (aligned with frame.cameras), at the cameras' size
/// scaled to width x height when given (0 = the camera's own size).
std::vector<MaskFile> oracle_masks(const contracts::Frame& frame, const std::vector<OracleBox>& boxes,
                                          int width = 0, int height = 0);

}  // namespace sot::masks

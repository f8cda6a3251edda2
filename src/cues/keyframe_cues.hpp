#pragma once
// The one way to a keyframe's virtual cues, for every command (`cues`, `render-cues`, `stats`,
// `cue-quality`, `render-tracklets`), the runner, training and the Python module: the boxes the
// masks are drawn from are looked up here (only oracle masks draw from boxes), then the cues are
// read back from the cue cache or generated. A new source of cues is added here, once.
#include <cstddef>
#include <vector>

#include "src/contracts/dataset.hpp"
#include "src/contracts/frame.hpp"
#include "src/cues/cache.hpp"
#include "src/cues/config.hpp"
#include "src/cues/generator.hpp"
#include "src/cues/virtual_points.hpp"
#include "src/masks/mask_source.hpp"
#include "src/masks/oracle_masks.hpp"

namespace sot::cues {

/// Where a keyframe's annotated boxes are found: its dataset (the contract) and keyframe. A frame
/// that belongs to no dataset (one the Python module handed a tracker, or built by hand) has none.
struct KeyframeOrigin {
  const contracts::Dataset* dataset = nullptr;
  std::size_t keyframe = 0;
};

/// The oracle-mask inputs of annotated boxes: each box labelled with the dataset's mask label of
/// its category (the segmentor class), or the category itself when it has none.
std::vector<masks::OracleBox> oracle_boxes(const contracts::Dataset& dataset, const std::vector<contracts::AnnotatedBox>& boxes);

/// The boxes `source`'s masks are drawn from: the keyframe's annotated boxes (oracle_boxes) when the
/// masks are oracle masks; none for every other source. InputError for oracle masks of a frame
/// without an origin, and the dataset's errors for a bad keyframe.
std::vector<masks::OracleBox> mask_boxes(const KeyframeOrigin& origin, const masks::MaskSource& source);

/// The keyframe's cues: read back from `cache` (may be null: none), or made from their source. With
/// virtual points from files (`points.from_files()`), read from the keyframe's file
/// (read_virtual_points; `source` and `config` unused; a missing file the source allows gives a set
/// with `without_file`); else generated from the source's masks (masks::load_masks +
/// generate_cues). Cached and made sets are bit-identical. Errors are read_virtual_points',
/// mask_boxes' and load_masks' InputErrors.
CueSet keyframe_cues(const contracts::Frame& frame, const KeyframeOrigin& origin, const masks::MaskSource& source,
                     const VirtualPoints& points, const CueConfig& config, CueCache* cache = nullptr);

}  // namespace sot::cues

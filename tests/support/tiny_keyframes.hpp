#pragma once
// Every keyframe of the generated tiny dataset (the CTest fixture `tiny_dataset`, SOTBENCH_TINY_ROOT,
// every scene), read through the dataset contract: the dataset, each keyframe with its annotated
// boxes, its Frame (scan read) and its mask files (the dataset's mask files, MaskSource `files`).
// Loaded once per test process. Used by the cue cache, mask source and `sotbench cues` tests.
#include <string>
#include <vector>

#include "datasets/nuscenes/dataset.hpp"
#include "src/contracts/dataset.hpp"
#include "src/contracts/frame.hpp"
#include "src/cues/keyframe_cues.hpp"
#include "src/masks/mask_file.hpp"
#include "src/masks/mask_source.hpp"

namespace sot::testing {

struct TinyKeyframes {
  nuscenes::Dataset dataset;
  std::vector<contracts::Keyframe> keyframes;
  std::vector<contracts::Frame> frames;                  ///< frames[i] is keyframes[i]'s
  std::vector<std::vector<masks::MaskFile>> mask_files;  ///< mask_files[i][c]: frames[i].cameras[c]'s

  /// The oracle-mask inputs of keyframes[i] (cues::oracle_boxes).
  std::vector<masks::OracleBox> oracle_boxes(std::size_t i) const { return cues::oracle_boxes(dataset, keyframes.at(i).boxes); }
};

inline const TinyKeyframes& tiny_keyframes() {
  static const TinyKeyframes t = [] {
    TinyKeyframes out{nuscenes::Dataset::open(SOTBENCH_TINY_ROOT, "v1.0-synth-tiny"), {}, {}, {}};
    std::vector<std::string> scenes;
    for (const auto& s : out.dataset.tables().scene) scenes.push_back(s.name);
    out.keyframes = out.dataset.keyframes(scenes);
    for (const auto& k : out.keyframes) {
      out.frames.push_back(out.dataset.frame(k.keyframe, true));
      out.mask_files.push_back(masks::load_masks(out.frames.back(), masks::MaskSource{}));
    }
    return out;
  }();
  return t;
}

}  // namespace sot::testing

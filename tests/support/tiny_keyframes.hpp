#pragma once
// Every keyframe of the generated tiny dataset (the CTest fixture `tiny_dataset`, SOTBENCH_TINY_ROOT,
// every scene), read through the libraries: its cue keyframe (GT boxes for oracle masks), its Frame
// (scan read) and its mask files (the dataset's mask files, MaskSource `files`). Loaded once per
// test process. Used by the cue cache, mask source and `sotbench cues` tests.
#include <string>
#include <vector>

#include "datasets/nuscenes/dataset.hpp"
#include "datasets/nuscenes/frames.hpp"
#include "src/contracts/frame.hpp"
#include "datasets/nuscenes/keyframes.hpp"
#include "src/masks/mask_source.hpp"
#include "src/masks/mask_file.hpp"

namespace sot::testing {

struct TinyKeyframes {
  std::vector<nuscenes::SampleKeyframe> keyframes;
  std::vector<contracts::Frame> frames;                     ///< frames[i] is keyframes[i]'s
  std::vector<std::vector<masks::MaskFile>> mask_files;     ///< mask_files[i][c]: frames[i].cameras[c]'s
};

inline const TinyKeyframes& tiny_keyframes() {
  static const TinyKeyframes t = [] {
    const nuscenes::Dataset d = nuscenes::Dataset::open(SOTBENCH_TINY_ROOT, "v1.0-synth-tiny");
    std::vector<std::string> scenes;
    for (const auto& s : d.tables().scene) scenes.push_back(s.name);
    TinyKeyframes out;
    out.keyframes = nuscenes::sample_keyframes(d, scenes);
    for (const auto& k : out.keyframes) {
      out.frames.push_back(nuscenes::make_frame(d, k.frame));
      out.mask_files.push_back(masks::load_masks(out.frames.back(), masks::MaskSource{}));
    }
    return out;
  }();
  return t;
}

}  // namespace sot::testing

#pragma once
// The one keyframe builder: a sample's keyframe (its LIDAR_TOP and camera sample_data) and an
// annotation's box, with one rule for bad samples (an InputError naming the sample or the
// annotation, never a sample skipped in silence). The tracklets (tracklets.cpp) and the dataset
// contract's keyframes, frames and annotations (dataset_contract.cpp) are all built here.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "datasets/nuscenes/dataset.hpp"
#include "datasets/nuscenes/protocol_data.hpp"
#include "src/contracts/dataset.hpp"
#include "src/core/box.hpp"

namespace sot::nuscenes {

/// A sample's keyframe records: the sample, its LIDAR_TOP and the cameras' keyframe sample_data.
struct KeyframeRefs {
  Index sample = kNone;
  Token sample_token;
  std::int64_t timestamp = 0;  ///< sample timestamp [us]
  Index lidar = kNone;         ///< the LIDAR_TOP keyframe sample_data
  std::array<Index, kCameraCount> cameras{kNone, kNone, kNone, kNone, kNone, kNone};  ///< taxonomy().camera_channels order
};

/// The keyframe of `sample`. InputError naming the sample_data table and the sample when it has
/// no LIDAR_TOP keyframe.
KeyframeRefs sample_keyframe(const Dataset& dataset, Index sample);

/// The box of a sample_annotation (global frame). InputError naming the annotation for a rotation
/// that is not a rotation (the rule of the records reader, box_rotation_wxyz).
Box annotation_box(const Dataset& dataset, Index annotation);

using contracts::AnnotatedBox;  ///< its category: the nuScenes category name

/// `sample`'s keyframe (the contract's: its handle is the sample's index) with every annotation of
/// the sample (the errors of sample_keyframe and annotation_box). The scene walk below and a
/// single sample's lookup (Dataset::annotations: the oracle boxes of the virtual cues) both build
/// it here.
contracts::Keyframe annotated_keyframe(const Dataset& dataset, Index sample);

/// The samples of the named scenes, scene by scene in the given order, each in time order (a name
/// that is not a scene of the dataset has none).
std::vector<contracts::Keyframe> sample_keyframes(const Dataset& dataset, const std::vector<std::string>& scene_names);


}  // namespace sot::nuscenes

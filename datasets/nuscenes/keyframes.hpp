#pragma once
// The one keyframe builder: a sample's keyframe (its LIDAR_TOP and camera sample_data) and an
// annotation's box, with one rule for bad samples (an InputError naming the sample or the
// annotation, never a sample skipped in silence). The tracklets (tracklets.cpp) and the keyframe
// passes over scenes (`sotbench cues`, `render-cues`, `stats`, `cue-quality`, training, the runner's
// oracle boxes, Python) both build their keyframes here.
#include <string>
#include <vector>

#include "datasets/nuscenes/dataset.hpp"
#include "datasets/nuscenes/tracklets.hpp"
#include "src/core/box.hpp"
#include "src/masks/oracle_masks.hpp"

namespace sot::nuscenes {

/// The keyframe of `sample`: sample, token, timestamp, LIDAR_TOP and the cameras' keyframes (the
/// fields of TrackletFrame that do not depend on an annotation). InputError naming the
/// sample_data table and the sample when it has no LIDAR_TOP keyframe.
TrackletFrame sample_keyframe(const Dataset& dataset, Index sample);

/// The box of a sample_annotation (global frame). InputError naming the annotation for a rotation
/// that is not a rotation (the rule of the records reader, box_rotation_wxyz).
Box annotation_box(const Dataset& dataset, Index annotation);

struct AnnotatedBox {
  Token token;           ///< sample_annotation
  Box box;               ///< global frame
  std::string category;  ///< nuScenes category name
  int num_lidar_pts = 0;
};

/// A keyframe with every annotation of its sample.
struct SampleKeyframe {
  TrackletFrame frame;   ///< sample, lidar and camera indices (annotation fields unused)
  std::vector<AnnotatedBox> boxes;
};

/// `sample`'s keyframe with every annotation of the sample (the errors of sample_keyframe and
/// annotation_box). The scene walk below and a single sample's lookup (the oracle boxes of the
/// virtual cues, src/cues/keyframe_cues.hpp) both build it here.
SampleKeyframe annotated_keyframe(const Dataset& dataset, Index sample);

/// The samples of the named scenes, scene by scene in the given order, each in time order (a name
/// that is not a scene of the dataset has none).
std::vector<SampleKeyframe> sample_keyframes(const Dataset& dataset, const std::vector<std::string>& scene_names);

/// The oracle-mask inputs of a keyframe: every box, labelled with the nuImages class of its
/// category (the taxonomy, protocol_data.hpp), or the category name when it has none.
std::vector<masks::OracleBox> oracle_boxes(const SampleKeyframe& k);

}  // namespace sot::nuscenes

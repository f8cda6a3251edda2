#pragma once
// What a human label adds to an object's true pose: per instance, a box slightly larger than the
// object (slack: the surface lies a few centimetres inside the faces; sizes stay constant per
// instance, as nuScenes keeps them), and per keyframe a small jitter of the centre and heading,
// for every box, static ones too.
#include <Eigen/Core>

#include "datasets/synth/motion_params.hpp"
#include "datasets/synth/random.hpp"
#include "src/core/box.hpp"

namespace sot::synth {

/// Per-instance slack [m]: added to the width (left + right) and length (front + back); the top
/// face lies `top` above the object's top, the bottom face `lift` above the ground.
struct BoxSlack {
  Eigen::Vector3d grow_wlh = Eigen::Vector3d::Zero();  ///< (w, l, top - lift)
  double lift = 0.0;
};

BoxSlack draw_slack(const AnnotationParams& params, Rng& rng);

/// The annotation box of an object whose true box (its own size, bottom on the ground) is `truth`:
/// the slack-enlarged size with the bottom `lift` above the object's bottom, then the keyframe's jitter.
Box annotation_box(const Box& truth, const BoxSlack& slack, const AnnotationParams& params, Rng& jitter);

}  // namespace sot::synth

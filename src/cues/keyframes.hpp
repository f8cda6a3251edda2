#pragma once
// The keyframes of a scene selection as the cue generator's inputs: each sample's LIDAR_TOP and
// camera keyframes (for nuscenes::make_frame) and every annotation of the sample with its box,
// category and the annotation's own point count. Used by `sotbench cues`, `sotbench render-cues`, the runner, the cue tests and the cue benchmark.
#include <algorithm>
#include <string>
#include <vector>

#include "datasets/nuscenes/protocol_data.hpp"
#include "datasets/nuscenes/dataset.hpp"
#include "datasets/nuscenes/tracklets.hpp"
#include "src/core/box.hpp"
#include "src/masks/oracle_masks.hpp"

namespace sot::cues {

struct AnnotatedBox {
  Token token;           ///< sample_annotation
  Box box;               ///< global frame
  std::string category;  ///< nuScenes category name
  int num_lidar_pts = 0;
};

struct CueKeyframe {
  nuscenes::TrackletFrame frame;   ///< sample, lidar and camera indices (annotation fields unused)
  std::vector<AnnotatedBox> boxes;
};

/// The samples of the named scenes, scene by scene in the given order, each in time order.
inline std::vector<CueKeyframe> cue_keyframes(const nuscenes::Dataset& dataset, const std::vector<std::string>& scene_names) {
  const nuscenes::Tables& t = dataset.tables();
  std::vector<std::vector<const nuscenes::SampleAnnotation*>> by_sample(t.sample.size());
  for (const auto& a : t.sample_annotation)
    if (a.sample_index != nuscenes::kNone) by_sample[static_cast<std::size_t>(a.sample_index)].push_back(&a);
  std::vector<CueKeyframe> out;
  for (const std::string& name : scene_names) {
    const nuscenes::Index scene = dataset.scene_by_name(name);
    if (scene == nuscenes::kNone) continue;
    std::vector<nuscenes::Index> samples;
    for (std::size_t s = 0; s < t.sample.size(); ++s)
      if (t.sample[s].scene_index == scene) samples.push_back(static_cast<nuscenes::Index>(s));
    std::stable_sort(samples.begin(), samples.end(), [&](nuscenes::Index a, nuscenes::Index b) {
      return t.sample[static_cast<std::size_t>(a)].timestamp < t.sample[static_cast<std::size_t>(b)].timestamp;
    });
    for (const nuscenes::Index s : samples) {
      CueKeyframe k;
      k.frame.sample = s;
      k.frame.sample_token = t.sample[static_cast<std::size_t>(s)].token;
      k.frame.timestamp = t.sample[static_cast<std::size_t>(s)].timestamp;
      k.frame.lidar = dataset.keyframe(s, "LIDAR_TOP");
      if (k.frame.lidar == nuscenes::kNone) continue;
      const auto& channels = nuscenes::taxonomy().camera_channels;
      for (std::size_t c = 0; c < channels.size(); ++c) k.frame.cameras[c] = dataset.keyframe(s, channels[c]);
      for (const nuscenes::SampleAnnotation* a : by_sample[static_cast<std::size_t>(s)]) {
        AnnotatedBox b;
        b.token = a->token;
        b.box.center = Eigen::Vector3d(a->translation[0], a->translation[1], a->translation[2]);
        b.box.wlh = Eigen::Vector3d(a->size[0], a->size[1], a->size[2]);
        b.box.orientation = box_rotation_wxyz({a->rotation[0], a->rotation[1], a->rotation[2], a->rotation[3]});
        const auto& inst = t.instance[static_cast<std::size_t>(a->instance_index)];
        if (inst.category_index != nuscenes::kNone) b.category = t.category[static_cast<std::size_t>(inst.category_index)].name;
        b.num_lidar_pts = a->num_lidar_pts;
        k.boxes.push_back(std::move(b));
      }
      out.push_back(std::move(k));
    }
  }
  return out;
}

/// The oracle-mask inputs of a keyframe: every box, labelled with the nuImages class of its
/// category (the taxonomy, datasets/nuscenes/protocol_data.hpp), or the category name when it has none.
inline std::vector<masks::OracleBox> oracle_boxes(const CueKeyframe& k) {
  std::vector<masks::OracleBox> out;
  for (const AnnotatedBox& b : k.boxes) {
    std::string label = nuscenes::taxonomy().segmentor_class(b.category);
    out.push_back({b.box, label.empty() ? b.category : label, b.token.str()});
  }
  return out;
}

}  // namespace sot::cues

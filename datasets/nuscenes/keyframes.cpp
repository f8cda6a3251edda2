#include "datasets/nuscenes/keyframes.hpp"

#include <algorithm>
#include <stdexcept>

#include "datasets/nuscenes/protocol_data.hpp"
#include "src/core/error.hpp"

namespace sot::nuscenes {

KeyframeRefs sample_keyframe(const Dataset& dataset, Index sample) {
  const Sample& s = dataset.tables().sample[static_cast<std::size_t>(sample)];
  KeyframeRefs f;
  f.sample = sample;
  f.sample_token = s.token;
  f.timestamp = s.timestamp;
  f.lidar = dataset.keyframe(sample, kLidarChannel);
  if (f.lidar == kNone)
    throw InputError(dataset.table_path("sample_data"), "sample " + s.token.str(), "no LIDAR_TOP keyframe sample_data for this sample");
  const auto& channels = taxonomy().camera_channels;
  for (std::size_t c = 0; c < channels.size(); ++c) f.cameras[c] = dataset.keyframe(sample, channels[c]);
  return f;
}

Box annotation_box(const Dataset& dataset, Index annotation) {
  const SampleAnnotation& a = dataset.tables().sample_annotation[static_cast<std::size_t>(annotation)];
  Box b;
  b.center = Eigen::Vector3d(a.translation[0], a.translation[1], a.translation[2]);
  b.wlh = Eigen::Vector3d(a.size[0], a.size[1], a.size[2]);
  try {
    b.orientation = box_rotation_wxyz(a.rotation);  // the rule of the records reader
  } catch (const std::invalid_argument& e) {
    throw InputError(dataset.table_path("sample_annotation"), "token " + a.token.str() + ": field \"rotation\"", e.what());
  }
  return b;
}

contracts::Keyframe annotated_keyframe(const Dataset& dataset, Index sample) {
  const Tables& t = dataset.tables();
  const KeyframeRefs refs = sample_keyframe(dataset, sample);  // the rule for a sample without LIDAR_TOP
  contracts::Keyframe k{static_cast<std::size_t>(refs.sample), refs.sample_token, refs.timestamp, {}};
  for (const Index ai : dataset.sample_annotations(sample)) {
    const SampleAnnotation& a = t.sample_annotation[static_cast<std::size_t>(ai)];
    AnnotatedBox b;
    b.token = a.token;
    b.box = annotation_box(dataset, ai);
    const auto& inst = t.instance[static_cast<std::size_t>(a.instance_index)];
    if (inst.category_index != kNone) b.category = t.category[static_cast<std::size_t>(inst.category_index)].name;
    b.num_lidar_pts = a.num_lidar_pts;
    b.tracking_category = taxonomy().tracking_category(b.category);
    k.boxes.push_back(std::move(b));
  }
  return k;
}

std::vector<contracts::Keyframe> sample_keyframes(const Dataset& dataset, const std::vector<std::string>& scene_names) {
  const Tables& t = dataset.tables();
  std::vector<contracts::Keyframe> out;
  for (const std::string& name : scene_names) {
    const Index scene = dataset.scene_by_name(name);
    if (scene == kNone) continue;
    std::vector<Index> samples;
    for (std::size_t s = 0; s < t.sample.size(); ++s)
      if (t.sample[s].scene_index == scene) samples.push_back(static_cast<Index>(s));
    std::stable_sort(samples.begin(), samples.end(), [&](Index a, Index b) {
      return t.sample[static_cast<std::size_t>(a)].timestamp < t.sample[static_cast<std::size_t>(b)].timestamp;
    });
    for (const Index s : samples) out.push_back(annotated_keyframe(dataset, s));
  }
  return out;
}

}  // namespace sot::nuscenes

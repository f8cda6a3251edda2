#include "datasets/nuscenes/tracklets.hpp"

#include <algorithm>
#include <set>
#include <unordered_set>

#include "datasets/nuscenes/keyframes.hpp"
#include "datasets/nuscenes/protocol_data.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"

namespace sot::nuscenes {

std::string TrackletRule::description() const {
  return "first annotation in a selected scene with num_lidar_pts >= " + std::to_string(min_first_frame_points) +
         "; frames first_annotation -> next (keyframes, every frame counted)";
}

std::vector<std::string> selected_scene_names(const SceneSelection& selection, const Dataset& dataset) {
  if (selection.split == "all") {
    std::vector<std::string> names;
    for (const auto& s : dataset.tables().scene) names.push_back(s.name);
    return names;
  }
  if (selection.split == "custom") {
    for (const auto& name : selection.scene_names) {
      if (dataset.scene_by_name(name) == kNone) {
        throw InputError(dataset.table_path("scene"), "scene " + quote_for_error(name),
                         "scene of the custom list is not in the dataset");
      }
    }
    return selection.scene_names;
  }
  const auto& splits = official_splits();
  const auto it = splits.find(selection.split);
  if (it == splits.end()) {
    std::string known = "all, custom";
    for (const auto& [name, _] : splits) known += ", " + name;
    throw InputError("", "split " + quote_for_error(selection.split), "unknown split (known: " + known + ")");
  }
  return it->second;
}

TrackletSet build_tracklets(const Dataset& dataset, const SceneSelection& selection,
                            const std::vector<std::string>& categories, const TrackletRule& rule) {
  const Taxonomy& tax = taxonomy();
  std::vector<std::string> wanted = categories.empty() ? tax.tracking_categories : categories;
  for (const auto& c : wanted) {
    if (std::find(tax.tracking_categories.begin(), tax.tracking_categories.end(), c) == tax.tracking_categories.end()) {
      throw InputError("", "category " + quote_for_error(c),
                       "unknown tracking category (Car, Pedestrian, Truck, Trailer, Bus, Bicycle, Motorcycle)");
    }
  }
  const std::vector<std::string> scene_list = selected_scene_names(selection, dataset);
  const std::unordered_set<std::string> scenes(scene_list.begin(), scene_list.end());
  const Tables& t = dataset.tables();

  TrackletSet set;
  set.fingerprint.version = dataset.version();
  set.fingerprint.split = selection.split;
  set.fingerprint.rule = rule.description();
  for (const auto& name : tax.tracking_categories) {
    if (std::find(wanted.begin(), wanted.end(), name) != wanted.end()) {
      set.fingerprint.category_order.push_back(name);
      set.fingerprint.per_category[name] = {};
    }
  }

  std::map<std::string, std::vector<Tracklet>> by_category;
  for (std::size_t i = 0; i < t.instance.size(); ++i) {
    const Instance& inst = t.instance[i];
    const std::string& nus_name = t.category[static_cast<std::size_t>(inst.category_index)].name;
    const std::string category = tax.tracking_category(nus_name);
    if (category.empty() || !set.fingerprint.per_category.count(category)) continue;
    if (inst.first_annotation_index == kNone) continue;
    // Only the first annotation is tested: it must lie in a selected scene and have enough points.
    const SampleAnnotation& first = t.sample_annotation[static_cast<std::size_t>(inst.first_annotation_index)];
    const Sample& first_sample = t.sample[static_cast<std::size_t>(first.sample_index)];
    const std::string& scene_name = t.scene[static_cast<std::size_t>(first_sample.scene_index)].name;
    if (!scenes.count(scene_name) || first.num_lidar_pts < rule.min_first_frame_points) continue;

    Tracklet tr;
    tr.instance_token = inst.token;
    tr.category = category;
    tr.category_name = nus_name;
    tr.scene_name = scene_name;
    std::unordered_set<Index> visited;
    for (Index a = inst.first_annotation_index; a != kNone; a = t.sample_annotation[static_cast<std::size_t>(a)].next_index) {
      if (!visited.insert(a).second) {
        throw InputError(dataset.table_path("sample_annotation"), "token " + t.sample_annotation[static_cast<std::size_t>(a)].token.str(),
                         "field \"next\": the chain of instance " + inst.token.str() + " loops");
      }
      const SampleAnnotation& ann = t.sample_annotation[static_cast<std::size_t>(a)];
      const KeyframeRefs k = sample_keyframe(dataset, ann.sample_index);
      TrackletFrame f;
      f.keyframe = static_cast<std::size_t>(k.sample);
      f.sample_token = k.sample_token;
      f.timestamp = k.timestamp;
      f.annotation_token = ann.token;
      f.gt_box = annotation_box(dataset, a);
      f.num_lidar_pts = ann.num_lidar_pts;
      f.ego_distance = (f.gt_box.center - dataset.ego2global(k.lidar).translation()).norm();
      tr.frames.push_back(f);
    }
    auto& counts = set.fingerprint.per_category[category];
    counts.tracklets += 1;
    counts.frames += static_cast<long>(tr.frames.size());
    by_category[category].push_back(std::move(tr));
  }
  for (const auto& name : set.fingerprint.category_order) {
    auto& v = by_category[name];
    std::move(v.begin(), v.end(), std::back_inserter(set.tracklets));
  }
  return set;
}

PointCloud load_frame_cloud(const Dataset& dataset, const TrackletFrame& frame, const CloudOptions& options) {
  PointCloud cloud = dataset.load_lidar_global(sample_keyframe(dataset, static_cast<Index>(frame.keyframe)).lidar);
  if (!options.gt_crop) return cloud;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (const auto& c : frame.gt_box.corners()) {
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  lo.array() -= options.gt_crop_offset;
  hi.array() += options.gt_crop_offset;
  return cloud.select(crop_indices_axis_aligned(0.5 * (lo + hi), 0.5 * (hi - lo), cloud.xyz));
}

}  // namespace sot::nuscenes

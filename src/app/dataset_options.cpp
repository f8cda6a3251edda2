#include "src/app/dataset_options.hpp"

#include "datasets/nuscenes/protocol_data.hpp"
#include "src/app/options.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"

namespace sot::app {

nuscenes::Dataset open_dataset(const DatasetOptions& o) {
  nuscenes::LoadOptions load;
  load.threads = o.threads;
  return nuscenes::Dataset::open(o.dataroot, o.version, load);
}

namespace {

std::string key_of(const DatasetOptions& o, const std::string& name, std::size_t i) {
  return o.source.empty() ? "--" + name : name + "[" + std::to_string(i) + "]";
}

void check_split(const DatasetOptions& o) {
  if (!o.scenes.empty()) return;
  if (const std::string problem = contracts::split_name_problem(o.split); !problem.empty())
    throw InputError(o.source, o.source.empty() ? "--split" : "split", problem);
}

}  // namespace

std::vector<std::string> selected_scenes(const DatasetOptions& o, const nuscenes::Dataset& dataset) {
  check_split(o);
  for (std::size_t i = 0; i < o.scenes.size(); ++i)
    if (dataset.scene_by_name(o.scenes[i]) == nuscenes::kNone)
      throw InputError(o.source, key_of(o, "scenes", i),
                       "scene " + quote_for_error(o.scenes[i]) + " is not in the dataset " + quote_for_error(dataset.table_path("scene")));
  nuscenes::SceneSelection selection;
  selection.split = o.scenes.empty() ? o.split : "custom";
  selection.scene_names = o.scenes;
  return nuscenes::selected_scene_names(selection, dataset);
}

namespace {

void check_categories(const DatasetOptions& o) {
  for (std::size_t i = 0; i < o.categories.size(); ++i)
    if (!(o.categories[i] == "all" && o.categories.size() == 1))
      if (const std::string problem = contracts::category_name_problem(o.categories[i]); !problem.empty())
        throw InputError(o.source, key_of(o, "categories", i), problem);
}

}  // namespace

std::vector<contracts::Keyframe> selected_keyframes(const nuscenes::Dataset& dataset, const DatasetOptions& selection) {
  return dataset.keyframes(selected_scenes(selection, dataset));
}

std::vector<std::string> expanded_categories(const std::vector<std::string>& categories) {
  if (categories.empty() || (categories.size() == 1 && categories[0] == "all")) return contracts::protocol_names().tracking_categories;
  return categories;
}

SelectedTracklets select_tracklets(const DatasetOptions& o, const nuscenes::Dataset& dataset) {
  check_categories(o);
  (void)selected_scenes(o, dataset);  // the names checked, where they were given
  nuscenes::SceneSelection selection;  // as given: the fingerprint records the split's name
  selection.split = o.scenes.empty() ? o.split : "custom";
  selection.scene_names = o.scenes;
  std::vector<std::string> categories = expanded_categories(o.categories);
  contracts::TrackletSet set = nuscenes::build_tracklets(dataset, selection, categories);
  return {std::move(set), std::move(categories)};
}

nlohmann::json fingerprint_json(const contracts::ProtocolFingerprint& fp) {
  nlohmann::json j;
  j["dataset_version"] = fp.version;
  j["split"] = fp.split;
  j["rule"] = fp.rule;
  j["categories"] = nlohmann::json::array();
  for (const auto& name : fp.category_order) {
    const auto& c = fp.per_category.at(name);
    j["categories"].push_back({{"category", name}, {"tracklets", c.tracklets}, {"frames", c.frames}});
  }
  j["total"] = {{"tracklets", fp.total_tracklets()}, {"frames", fp.total_frames()}};
  return j;
}

LoadedTracklets load_tracklets(const DatasetOptions& o) {
  // Names checked before the (long) loading where they do not depend on the data.
  check_split(o);
  check_categories(o);
  nuscenes::Dataset dataset = open_dataset(o);
  SelectedTracklets selected = select_tracklets(o, dataset);
  return {std::move(dataset), std::move(selected.set), std::move(selected.categories)};
}

}  // namespace sot::app

#pragma once
// The options every command that works on a split's tracklets shares (--dataroot, --version,
// --split, --scenes, --categories, --threads), and the one way they open the data.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "datasets/nuscenes/tracklets.hpp"

namespace sot::app {

struct DatasetOptions {
  std::string dataroot;
  std::string version = "v1.0-trainval";
  std::string split = "val";
  std::vector<std::string> scenes;      ///< explicit scene names (override split)
  std::vector<std::string> categories;  ///< tracking categories; "all" = the seven
  int threads = 0;                      ///< 0 = all hardware threads; results do not depend on it
  /// Where the selection was given: "" = the command line (errors name --split, --categories,
  /// --scenes), else the config file (errors name FILE: split, categories[i], scenes[i]).
  std::string source;
};

struct LoadedTracklets {
  nuscenes::Dataset dataset;
  contracts::TrackletSet set;
  std::vector<std::string> categories;  ///< the categories asked for, "all" expanded
};

/// The scene names the selection stands for (its split's, or --scenes / scenes), checked: an
/// unknown split, or a scene the dataset does not have, is an InputError naming where it was
/// given (`source`). The one scene selection of every command.
std::vector<std::string> selected_scenes(const DatasetOptions& o, const nuscenes::Dataset& dataset);

/// The keyframes of the selection's scenes (selected_scenes: errors name where they were given).
std::vector<contracts::Keyframe> selected_keyframes(const nuscenes::Dataset& dataset, const DatasetOptions& selection);

/// The categories asked for with "all" (or none) expanded to the seven tracking categories.
std::vector<std::string> expanded_categories(const std::vector<std::string>& categories);

/// The protocol's tracklets of the selection in an open dataset (o.dataroot, o.version and
/// o.threads unused). A split, category or scene name the data does not have is an InputError
/// naming where it was given (`source`).
struct SelectedTracklets {
  contracts::TrackletSet set;
  std::vector<std::string> categories;  ///< the categories asked for, "all" expanded
};
SelectedTracklets select_tracklets(const DatasetOptions& o, const nuscenes::Dataset& dataset);

/// The fingerprint as `sotbench tracklets --json` writes it (dataset_version, split, rule, the
/// tracklets and frames of each category, the total).
nlohmann::json fingerprint_json(const contracts::ProtocolFingerprint& fp);

/// Opens <dataroot>/<version> with o.threads loading threads (nuscenes::Dataset::open's errors).
nuscenes::Dataset open_dataset(const DatasetOptions& o);

/// Opens the dataset and builds the protocol's tracklets of the selection (select_tracklets; the
/// names that do not depend on the data are checked before the loading).
LoadedTracklets load_tracklets(const DatasetOptions& o);

}  // namespace sot::app

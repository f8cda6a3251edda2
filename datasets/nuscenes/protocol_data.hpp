#pragma once
// The devkit's part of the protocol's fixed data, embedded in the binary at build time from configs/
// (src/contracts/protocol.hpp): the scene lists of the official splits (nuscenes_splits.json) and
// the taxonomy (nuscenes_taxonomy.json). The taxonomy is the protocol's names (contracts::ProtocolNames:
// tracking categories, segmentor classes, camera order) plus the devkit's category names, the
// category -> tracking category and -> segmentor class maps and the mean sizes: code uses
// taxonomy() or contracts::protocol_names(), never a copy.
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "src/contracts/protocol.hpp"

namespace sot::nuscenes {

using contracts::embedded_splits_json;
using contracts::embedded_taxonomy_json;
/// Cameras of a nuScenes sample (ids 0-5, datasets/nuscenes/PROTOCOL.md section 5).
using contracts::kCameraCount;

struct Taxonomy : contracts::ProtocolNames {
  std::map<std::string, std::string> category_of_name;      ///< nuScenes name -> tracking category
  std::map<std::string, Eigen::Vector3d> mean_size_wlh;     ///< tracking category -> mean [w, l, h] [m]
  std::vector<std::string> nuscenes_categories;             ///< the 23 category names
  std::vector<std::string> attributes;                      ///< the 8 attribute names
  std::map<std::string, std::string> segmentor_class_of;    ///< nuScenes name -> nuImages class (absent: none)

  /// Tracking category of a nuScenes category name, or "" when the name is ignored.
  std::string tracking_category(const std::string& nuscenes_name) const;
  /// nuImages class a segmentor gives an object of a nuScenes category, or "" when none.
  std::string segmentor_class(const std::string& nuscenes_name) const;
};

/// Parses a taxonomy file's JSON (the layout of configs/nuscenes_taxonomy.json), checking that
/// every list refers to known names; `file` names it in errors. The split names are the embedded ones.
Taxonomy parse_taxonomy(std::string_view json, const std::string& file);

/// The embedded taxonomy (parsed once).
const Taxonomy& taxonomy();
/// Official scene splits by name: train, train_detect, train_track, val, test, mini_train, mini_val.
const std::map<std::string, std::vector<std::string>>& official_splits();

}  // namespace sot::nuscenes

#pragma once
// The protocol's fixed data, embedded in the binary at build time from configs/:
// the official scene splits (nuscenes_splits.json) and the taxonomy (nuscenes_taxonomy.json).
// The taxonomy is the one source of the tracking categories, the nuImages segmentor classes, the
// category -> segmentor class map and the camera order: code uses taxonomy(), never a copy.
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace sot::nuscenes {

/// Raw JSON text of configs/nuscenes_splits.json and configs/nuscenes_taxonomy.json.
std::string_view embedded_splits_json();
std::string_view embedded_taxonomy_json();

/// Cameras of a nuScenes sample (ids 0-5, datasets/nuscenes/PROTOCOL.md section 5).
inline constexpr std::size_t kCameraCount = 6;

struct Taxonomy {
  std::vector<std::string> tracking_categories;             ///< Car, Pedestrian, Truck, Trailer, Bus, Bicycle, Motorcycle
  std::vector<std::string> table1_categories;               ///< the paper's Table I: Car, Pedestrian, Truck, Trailer, Bus
  std::map<std::string, std::string> category_of_name;      ///< nuScenes name -> tracking category
  std::map<std::string, Eigen::Vector3d> mean_size_wlh;     ///< tracking category -> mean [w, l, h] [m]
  std::vector<std::string> nuscenes_categories;             ///< the 23 category names
  std::vector<std::string> attributes;                      ///< the 8 attribute names
  std::vector<std::string> segmentor_classes;               ///< the 10 nuImages classes
  std::map<std::string, std::string> segmentor_class_of;    ///< nuScenes name -> nuImages class (absent: none)
  std::vector<std::string> camera_channels;                 ///< the kCameraCount cameras, CAM_FRONT first (camera ids 0-5)

  /// Tracking category of a nuScenes category name, or "" when the name is ignored.
  std::string tracking_category(const std::string& nuscenes_name) const;
  /// nuImages class a segmentor gives an object of a nuScenes category, or "" when none.
  std::string segmentor_class(const std::string& nuscenes_name) const;
  /// Camera id (0-5) of a channel name, or -1.
  int camera_id(std::string_view channel) const;
};

/// Parses a taxonomy file's JSON (the layout of configs/nuscenes_taxonomy.json), checking that
/// every list refers to known names; `file` names it in errors.
Taxonomy parse_taxonomy(std::string_view json, const std::string& file);

/// The embedded taxonomy (parsed once).
const Taxonomy& taxonomy();
/// Official scene splits by name: train, train_detect, train_track, val, test, mini_train, mini_val.
const std::map<std::string, std::vector<std::string>>& official_splits();

}  // namespace sot::nuscenes

#pragma once
// The protocol's names: the vocabulary every stage after the dataset speaks. The tracking categories
// and their table order, the five of the paper's Table I, the segmentor classes and the camera order
// of the MVCTrack release's files, and the split names a selection may give. They are the protocol's
// (datasets/nuscenes/PROTOCOL.md sections 1, 2 and 5), not a devkit's: a dataset maps its own
// categories and cameras onto them. Read once from the embedded configs/nuscenes_taxonomy.json and
// configs/nuscenes_splits.json; the devkit's part of the same files (category names, attributes,
// mean sizes, the scene lists of the splits) is read by datasets/nuscenes.
#include <string>
#include <string_view>
#include <vector>

namespace sot::contracts {

/// Cameras of a keyframe (ids 0-5 of the MVCTrack release).
inline constexpr std::size_t kCameraCount = 6;

struct ProtocolNames {
  std::vector<std::string> tracking_categories;  ///< Car, Pedestrian, Truck, Trailer, Bus, Bicycle, Motorcycle (table order)
  std::vector<std::string> table1_categories;    ///< the paper's Table I: Car, Pedestrian, Truck, Trailer, Bus
  std::vector<std::string> segmentor_classes;    ///< the 10 nuImages classes, in the one-hot order of the release's files
  std::vector<std::string> camera_channels;      ///< the kCameraCount cameras, CAM_FRONT first (camera ids 0-5)
  std::vector<std::string> splits;               ///< the official split names (a selection may also say "all" or "custom")

  /// Camera id (0-5) of a channel name, or -1.
  int camera_id(std::string_view channel) const;
};

/// Raw JSON text of configs/nuscenes_taxonomy.json and configs/nuscenes_splits.json, embedded at build time.
std::string_view embedded_taxonomy_json();
std::string_view embedded_splits_json();

/// The protocol's names of a taxonomy file's JSON and a splits file's JSON; `file` names the
/// taxonomy in errors (the splits file is the embedded one's layout: {"splits": {name: [scenes]}}).
ProtocolNames parse_protocol_names(std::string_view taxonomy_json, std::string_view splits_json, const std::string& file);

/// The embedded protocol names (parsed once).
const ProtocolNames& protocol_names();

/// "" when `split` is a split name a selection may give, else the problem (naming the known ones).
std::string split_name_problem(const std::string& split);
/// "" when `category` is a tracking category, else the problem (naming the known ones).
std::string category_name_problem(const std::string& category);

}  // namespace sot::contracts

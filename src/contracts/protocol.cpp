#include "src/contracts/protocol.hpp"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "src/core/error_text.hpp"
#include "src/core/params.hpp"

#include "src/contracts/protocol_embedded.hpp"

namespace sot::contracts {

std::string_view embedded_taxonomy_json() { return kEmbeddedTaxonomyJson; }
std::string_view embedded_splits_json() { return kEmbeddedSplitsJson; }

int ProtocolNames::camera_id(std::string_view channel) const {
  for (std::size_t i = 0; i < camera_channels.size(); ++i)
    if (camera_channels[i] == channel) return static_cast<int>(i);
  return -1;
}

ProtocolNames parse_protocol_names(std::string_view taxonomy_json, std::string_view splits_json, const std::string& file) {
  const nlohmann::json j = params::parse(taxonomy_json, file);
  const params::Value root(j, file);
  ProtocolNames n;
  n.segmentor_classes = root.get<std::vector<std::string>>("nuimages_segmentor_classes", params::Check::non_empty());
  // Print order of the paper: Car, Pedestrian, Truck, Trailer, Bus, then Bicycle, Motorcycle.
  n.tracking_categories = root.get<std::vector<std::string>>("tracking_category_order", params::Check::non_empty());
  n.table1_categories = root.get<std::vector<std::string>>("table1_categories", params::Check::one_of(n.tracking_categories));
  n.camera_channels = root.at("cameras").get<std::vector<std::string>>("order", params::Check::count(kCameraCount));
  const std::string splits_file = "configs/nuscenes_splits.json (embedded)";
  const nlohmann::json s = params::parse(splits_json, splits_file);
  for (const auto& [name, _] : params::Value(s, splits_file).at("splits").members()) n.splits.push_back(name);
  return n;
}

const ProtocolNames& protocol_names() {
  static const ProtocolNames names =
      parse_protocol_names(embedded_taxonomy_json(), embedded_splits_json(), "configs/nuscenes_taxonomy.json (embedded)");
  return names;
}

namespace {
std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}
}  // namespace

std::string split_name_problem(const std::string& split) {
  const auto& splits = protocol_names().splits;
  if (split == "all" || split == "custom" || std::find(splits.begin(), splits.end(), split) != splits.end()) return "";
  return "unknown split " + quote_for_error(split) + " (known: all, custom, " + joined(splits) + ")";
}

std::string category_name_problem(const std::string& category) {
  const auto& known = protocol_names().tracking_categories;
  if (std::find(known.begin(), known.end(), category) != known.end()) return "";
  return "unknown tracking category " + quote_for_error(category) + " (" + joined(known) + ")";
}

}  // namespace sot::contracts

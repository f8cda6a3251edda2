#include "datasets/nuscenes/protocol_data.hpp"

#include <nlohmann/json.hpp>

#include "src/core/params.hpp"

namespace sot::nuscenes {

std::string Taxonomy::tracking_category(const std::string& nuscenes_name) const {
  const auto it = category_of_name.find(nuscenes_name);
  return it == category_of_name.end() ? std::string() : it->second;
}

std::string Taxonomy::segmentor_class(const std::string& nuscenes_name) const {
  const auto it = segmentor_class_of.find(nuscenes_name);
  return it == segmentor_class_of.end() ? std::string() : it->second;
}

Taxonomy parse_taxonomy(std::string_view json, const std::string& file) {
  const nlohmann::json j = params::parse(json, file);
  const params::Value root(j, file);
  root.allow_only({"categories", "attributes", "visibility", "tracking_category_order", "table1_categories", "tracking_categories", "mean_size_wlh",
                   "nuimages_segmentor_classes", "segmentor_class_of_category", "lidar_top", "cameras"});
  Taxonomy t;
  static_cast<contracts::ProtocolNames&>(t) = contracts::parse_protocol_names(json, embedded_splits_json(), file);
  t.nuscenes_categories = root.get<std::vector<std::string>>("categories", params::Check::non_empty());
  t.attributes = root.get<std::vector<std::string>>("attributes");
  const params::Value tracking = root.at("tracking_categories");
  tracking.allow_only(t.tracking_categories);
  for (const auto& cat : t.tracking_categories)
    for (const auto& name : tracking.get<std::vector<std::string>>(cat, params::Check::one_of(t.nuscenes_categories)))
      t.category_of_name[name] = cat;
  const params::Value sizes = root.at("mean_size_wlh");
  sizes.allow_only(t.tracking_categories);
  for (const auto& cat : t.tracking_categories) {
    const auto wlh = sizes.get<std::array<double, 3>>(cat, params::Range::above(0));
    t.mean_size_wlh[cat] = Eigen::Vector3d(wlh[0], wlh[1], wlh[2]);
  }
  const params::Value classes = root.at("segmentor_class_of_category");
  classes.allow_only(t.nuscenes_categories);
  for (const auto& [name, cls] : classes.members()) t.segmentor_class_of[name] = cls.as<std::string>(params::Check::one_of(t.segmentor_classes));
  return t;
}

const Taxonomy& taxonomy() {
  static const Taxonomy tax = parse_taxonomy(embedded_taxonomy_json(), "configs/nuscenes_taxonomy.json (embedded)");
  return tax;
}

const std::map<std::string, std::vector<std::string>>& official_splits() {
  static const auto splits = [] {
    const std::string file = "configs/nuscenes_splits.json (embedded)";
    const nlohmann::json j = params::parse(embedded_splits_json(), file);
    std::map<std::string, std::vector<std::string>> out;
    for (const auto& [name, scenes] : params::Value(j, file).at("splits").members()) out[name] = scenes.as<std::vector<std::string>>();
    return out;
  }();
  return splits;
}

}  // namespace sot::nuscenes

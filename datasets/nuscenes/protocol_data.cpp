#include "datasets/nuscenes/protocol_data.hpp"

#include <nlohmann/json.hpp>

#include "datasets/nuscenes/protocol_data_embedded.hpp"

namespace sot::nuscenes {

std::string_view embedded_splits_json() { return kEmbeddedSplitsJson; }
std::string_view embedded_taxonomy_json() { return kEmbeddedTaxonomyJson; }

std::string Taxonomy::tracking_category(const std::string& nuscenes_name) const {
  const auto it = category_of_name.find(nuscenes_name);
  return it == category_of_name.end() ? std::string() : it->second;
}

const Taxonomy& taxonomy() {
  static const Taxonomy tax = [] {
    const auto j = nlohmann::json::parse(embedded_taxonomy_json());
    Taxonomy t;
    t.nuscenes_categories = j.at("categories").get<std::vector<std::string>>();
    t.attributes = j.at("attributes").get<std::vector<std::string>>();
    t.segmentor_classes = j.at("nuimages_segmentor_classes").get<std::vector<std::string>>();
    // Print order of the paper: Car, Pedestrian, Truck, Trailer, Bus, then Bicycle, Motorcycle.
    t.tracking_categories = {"Car", "Pedestrian", "Truck", "Trailer", "Bus", "Bicycle", "Motorcycle"};
    for (const auto& [cat, names] : j.at("tracking_categories").items()) {
      for (const auto& n : names) t.category_of_name[n.get<std::string>()] = cat;
    }
    for (const auto& [cat, wlh] : j.at("mean_size_wlh").items()) {
      t.mean_size_wlh[cat] = Eigen::Vector3d(wlh.at(0).get<double>(), wlh.at(1).get<double>(), wlh.at(2).get<double>());
    }
    return t;
  }();
  return tax;
}

const std::map<std::string, std::vector<std::string>>& official_splits() {
  static const auto splits = [] {
    const auto j = nlohmann::json::parse(embedded_splits_json());
    return j.at("splits").get<std::map<std::string, std::vector<std::string>>>();
  }();
  return splits;
}

}  // namespace sot::nuscenes

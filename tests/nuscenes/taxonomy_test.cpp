// The taxonomy (configs/nuscenes_taxonomy.json, embedded): the protocol's names
// (src/contracts/protocol.hpp) and the devkit's part, the category -> tracking category and
// -> segmentor class maps and the mean sizes.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "datasets/nuscenes/protocol_data.hpp"
#include "src/core/error.hpp"
#include "tests/support/input_error.hpp"

namespace sot::nuscenes {
namespace {

TEST(Taxonomy, ExtendsTheProtocolsNames) {
  // One parser reads the protocol's names of the file (src/contracts/protocol.hpp); the taxonomy adds the devkit's part.
  const contracts::ProtocolNames& names = taxonomy();
  EXPECT_EQ(names.tracking_categories, contracts::protocol_names().tracking_categories);
  EXPECT_EQ(names.table1_categories, contracts::protocol_names().table1_categories);
  EXPECT_EQ(names.segmentor_classes, contracts::protocol_names().segmentor_classes);
  EXPECT_EQ(names.camera_channels, contracts::protocol_names().camera_channels);
  EXPECT_EQ(names.splits, contracts::protocol_names().splits);
  // The split names are the keys of the scene lists.
  std::vector<std::string> keys;
  for (const auto& [name, scenes] : official_splits()) keys.push_back(name);
  EXPECT_EQ(keys, contracts::protocol_names().splits);
}

TEST(Taxonomy, CategoriesAndSegmentorClasses) {
  const Taxonomy& t = taxonomy();
  EXPECT_EQ(t.tracking_categories, (std::vector<std::string>{"Car", "Pedestrian", "Truck", "Trailer", "Bus", "Bicycle", "Motorcycle"}));
  EXPECT_EQ(t.tracking_category("human.pedestrian.police_officer"), "Pedestrian");
  EXPECT_EQ(t.tracking_category("human.pedestrian.wheelchair"), "");  // PROTOCOL section 2: ignored
  EXPECT_EQ(t.segmentor_classes.size(), 10u);
  EXPECT_EQ(t.segmentor_class("vehicle.bus.bendy"), "bus");
  EXPECT_EQ(t.segmentor_class("movable_object.trafficcone"), "traffic_cone");
  EXPECT_EQ(t.segmentor_class("animal"), "");
  // Every tracking category has a segmentor class and a mean size.
  for (const auto& [name, category] : t.category_of_name) {
    EXPECT_NE(t.segmentor_class(name), "") << name;
    EXPECT_EQ(t.mean_size_wlh.count(category), 1u) << category;
  }
}

TEST(Taxonomy, BadFileNamesTheKey) {
  nlohmann::json j = nlohmann::json::parse(embedded_taxonomy_json());
  auto error = [](const nlohmann::json& bad) { return sot::testing::input_error_of([&] { parse_taxonomy(bad.dump(), "tax.json"); }); };
  EXPECT_EQ(error(j), "(no error)");
  nlohmann::json bad = j;
  bad["segmentor_class_of_category"]["vehicle.car"] = "sedan";
  EXPECT_EQ(error(bad).rfind("tax.json: segmentor_class_of_category.vehicle.car: \"sedan\" is not one of: car, ", 0), 0u) << error(bad);
  bad = j;
  bad["cameras"]["order"].erase(5);
  EXPECT_EQ(error(bad), "tax.json: cameras.order: has 5 elements, expected 6");
  bad = j;
  bad["tracking_categories"]["Van"] = nlohmann::json::array();
  EXPECT_EQ(error(bad), "tax.json: tracking_categories.Van: unknown key 'Van'");
  bad = j;
  bad["tracking_categories"]["Car"] = {"vehicle.cart"};
  EXPECT_EQ(error(bad).rfind("tax.json: tracking_categories.Car[0]: \"vehicle.cart\" is not one of: ", 0), 0u) << error(bad);
}

}  // namespace
}  // namespace sot::nuscenes

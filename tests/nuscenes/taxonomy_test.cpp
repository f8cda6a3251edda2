// The taxonomy (configs/nuscenes_taxonomy.json, embedded), the one source of the tracking
// categories, the nuImages segmentor classes, the category -> class map and the camera order.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "datasets/nuscenes/protocol_data.hpp"
#include "src/core/error.hpp"
#include "tests/support/input_error.hpp"

namespace sot::nuscenes {
namespace {

TEST(Taxonomy, CameraOrderIsTheProtocolsCameraIds) {
  // PROTOCOL section 5: camera ids 0-5 of the MVP / MVCTrack releases.
  const std::vector<std::string> ids = {"CAM_FRONT", "CAM_FRONT_RIGHT", "CAM_BACK_RIGHT", "CAM_BACK", "CAM_BACK_LEFT", "CAM_FRONT_LEFT"};
  EXPECT_EQ(taxonomy().camera_channels, ids);
  EXPECT_EQ(taxonomy().camera_channels.size(), kCameraCount);
  EXPECT_EQ(taxonomy().camera_id("CAM_BACK"), 3);
  EXPECT_EQ(taxonomy().camera_id("LIDAR_TOP"), -1);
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

// The protocol's names (src/contracts/protocol.hpp), read from the embedded taxonomy and splits:
// the vocabulary every stage after the dataset speaks, and the checks of names given before any
// data is opened.
#include <gtest/gtest.h>

#include "src/contracts/protocol.hpp"
#include "src/core/error.hpp"
#include "tests/support/input_error.hpp"

namespace sot::contracts {
namespace {

TEST(ProtocolNames, CameraOrderIsTheReleasesCameraIds) {
  // PROTOCOL section 5: camera ids 0-5 of the MVP / MVCTrack releases.
  const std::vector<std::string> ids = {"CAM_FRONT", "CAM_FRONT_RIGHT", "CAM_BACK_RIGHT", "CAM_BACK", "CAM_BACK_LEFT", "CAM_FRONT_LEFT"};
  EXPECT_EQ(protocol_names().camera_channels, ids);
  EXPECT_EQ(protocol_names().camera_channels.size(), kCameraCount);
  EXPECT_EQ(protocol_names().camera_id("CAM_BACK"), 3);
  EXPECT_EQ(protocol_names().camera_id("LIDAR_TOP"), -1);
}

TEST(ProtocolNames, CategoriesClassesAndSplits) {
  const ProtocolNames& n = protocol_names();
  EXPECT_EQ(n.tracking_categories, (std::vector<std::string>{"Car", "Pedestrian", "Truck", "Trailer", "Bus", "Bicycle", "Motorcycle"}));
  EXPECT_EQ(n.table1_categories, (std::vector<std::string>{"Car", "Pedestrian", "Truck", "Trailer", "Bus"}));
  ASSERT_EQ(n.segmentor_classes.size(), 10u);
  EXPECT_EQ(n.segmentor_classes.front(), "car");
  EXPECT_EQ(n.splits, (std::vector<std::string>{"mini_train", "mini_val", "test", "train", "train_detect", "train_track", "val"}));
}

TEST(ProtocolNames, NameChecksListTheKnownNames) {
  EXPECT_EQ(split_name_problem("val"), "");
  EXPECT_EQ(split_name_problem("all"), "");
  EXPECT_EQ(split_name_problem("custom"), "");
  EXPECT_EQ(split_name_problem("vall"),
            "unknown split \"vall\" (known: all, custom, mini_train, mini_val, test, train, train_detect, train_track, val)");
  EXPECT_EQ(category_name_problem("Bus"), "");
  EXPECT_EQ(category_name_problem("car"), "unknown tracking category \"car\" (Car, Pedestrian, Truck, Trailer, Bus, Bicycle, Motorcycle)");
}

TEST(ProtocolNames, BadTaxonomyNamesTheKey) {
  auto error = [](std::string_view taxonomy) {
    return sot::testing::input_error_of([&] { parse_protocol_names(taxonomy, embedded_splits_json(), "tax.json"); });
  };
  EXPECT_EQ(error(embedded_taxonomy_json()), "(no error)");
  EXPECT_EQ(error("{").rfind("tax.json", 0), 0u) << error("{");
  EXPECT_EQ(error(R"({"nuimages_segmentor_classes": ["car"], "tracking_category_order": ["Car"], "table1_categories": ["Bus"],
                      "cameras": {"order": ["A", "B", "C", "D", "E", "F"]}})")
                .rfind("tax.json: table1_categories[0]: \"Bus\" is not one of: Car", 0),
            0u);
  EXPECT_EQ(error(R"({"nuimages_segmentor_classes": ["car"], "tracking_category_order": ["Car"], "table1_categories": ["Car"],
                      "cameras": {"order": ["A"]}})"),
            "tax.json: cameras.order: has 1 elements, expected 6");
}

}  // namespace
}  // namespace sot::contracts

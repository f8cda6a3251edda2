// The paper's tables (configs/paper_tables.json) read with the one parameter reader: the embedded
// copy parses, and a bad layout is an InputError naming the field.
#include <gtest/gtest.h>

#include "eval/paper_reference.hpp"
#include "src/core/error.hpp"
#include "tests/support/input_error.hpp"

namespace sot::eval {
namespace {

std::string error_of(const std::string& json) {
  return sot::testing::input_error_of([&] { parse_paper_tables(json, "t.json"); });
}

std::string tables_with_table1_row(const std::string& row) {
  const std::string empty = R"({"rows": []})";
  return R"({"table1_main": {"frames": {"Car": 10}, "rows": [)" + row + R"(]}, "table2_sampling_strategy": )" + empty +
         R"(, "table3_small_objects": )" + empty + R"(, "table4_distance": )" + empty + R"(, "table5_resolution": )" + empty +
         R"(, "table6_generalization": )" + empty +
         R"(, "figure1_point_statistics": {"raw": {"lt50": 0.81, "gt300": 0.07}, "with_virtual_cues": {"lt50": 0.55}}})";
}

TEST(PaperTables, EmbeddedCopyParses) {
  const PaperTables& t = paper_tables();
  EXPECT_EQ(t.table1_frames.at("Mean"), 117278);
  ASSERT_FALSE(t.table1.empty());
  EXPECT_EQ(t.table1[0].tracker, "SC3D");
  EXPECT_EQ(t.table1[0].venue, "CVPR'19");
  EXPECT_DOUBLE_EQ(t.table1[0].results.at("Car")->success, 22.31);
  EXPECT_EQ(t.table2.size(), 3u);
  EXPECT_EQ(t.table2[0].range, "1");
  ASSERT_EQ(t.table6.size(), 2u);
  EXPECT_EQ(t.table6[0].modality, "L+S");
  EXPECT_DOUBLE_EQ(t.figure1.raw_below_50, 0.81);  // Fig. 1, the generator's calibration targets
  EXPECT_DOUBLE_EQ(t.figure1.raw_above_300, 0.07);
  EXPECT_DOUBLE_EQ(t.figure1.cues_below_50, 0.55);
}

TEST(PaperTables, BadLayoutNamesTheField) {
  EXPECT_EQ(error_of(tables_with_table1_row(R"({"tracker": "X", "results": {"Car": {"success": 50, "precision": 40}}})")), "(no error)");
  EXPECT_EQ(error_of(tables_with_table1_row(R"({"tracker": "X", "results": {"Cars": null}})")),
            "t.json: table1_main.rows[0].results.Cars: unknown key 'Cars' (did you mean 'Car'?)");
  EXPECT_EQ(error_of(tables_with_table1_row(R"({"tracker": "X", "results": {"Car": {"success": 150, "precision": 40}}})")),
            "t.json: table1_main.rows[0].results.Car.success: 150 is out of range (must be 0..100)");
  EXPECT_EQ(error_of(tables_with_table1_row(R"({"tracker": "X", "results": {"Car": {"success": 50}}})")),
            "t.json: table1_main.rows[0].results.Car: missing field \"precision\"");
  EXPECT_EQ(error_of(tables_with_table1_row(R"({"results": {}})")), "t.json: table1_main.rows[0]: missing field \"tracker\"");
  EXPECT_EQ(error_of(tables_with_table1_row(R"({"tracker": "X", "results": {"Car": {"success": 1e999, "precision": 1}}})")).rfind(
                "t.json: line 1, column ", 0),
            0u);
  EXPECT_EQ(error_of("{}"), "t.json: missing field \"table1_main\"");
  std::string bad_share = tables_with_table1_row("");
  bad_share.replace(bad_share.find("0.81"), 4, "81");
  EXPECT_EQ(error_of(bad_share), "t.json: figure1_point_statistics.raw.lt50: 81 is out of range (must be 0..1)");
}

}  // namespace
}  // namespace sot::eval

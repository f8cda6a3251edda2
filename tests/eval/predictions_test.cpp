// Predictions files: both formats, round trip, and every bad-input message naming the line.
#include <gtest/gtest.h>

#include "eval/predictions.hpp"
#include "src/core/error.hpp"

namespace {

using namespace sot::eval;

const std::string kT = "0123456789abcdef0123456789abcdef";
const std::string kS = "fedcba9876543210fedcba9876543210";

std::string record(const std::string& extra = "", const std::string& size = "[1.9,4.5,1.6]") {
  return "{\"tracklet_token\":\"" + kT + "\",\"sample_token\":\"" + kS +
         "\",\"translation\":[1,2,3],\"size\":" + size + ",\"rotation\":[1,0,0,0]" + extra + "}";
}

std::string error_jsonl(const std::string& text) {
  try {
    parse_predictions_jsonl(text, "p.jsonl", "default");
  } catch (const sot::InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string error_csv(const std::string& text) {
  try {
    parse_predictions_csv(text, "p.csv", "default");
  } catch (const sot::InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Predictions, ParsesJsonLinesWithRunsAndVariables) {
  const std::string text = record() + "\n\n" +
                           record(",\"tracker\":\"MVCTrack\",\"variant\":\"s3\",\"vars\":{\"strategy\":3,\"cues\":\"on\","
                                  "\"lambda\":120.5,\"gt_crop\":false},\"num_points_with_cues\":77") +
                           "\n";
  const PredictionSet set = parse_predictions_jsonl(text, "p.jsonl", "default");
  ASSERT_EQ(set.records.size(), 2u);
  EXPECT_EQ(set.runs.size(), 2u);
  EXPECT_EQ(set.runs[set.records[0].run].tracker, "default");
  EXPECT_EQ(set.runs[set.records[1].run].label(), "MVCTrack [s3]");
  EXPECT_EQ(set.records[1].line, 3);
  EXPECT_EQ(set.records[1].num_points_with_cues, 77);
  EXPECT_EQ(set.records[0].num_points_with_cues, -1);
  const VarSet expected{{"cues", "on"}, {"gt_crop", "false"}, {"lambda", "120.5"}, {"strategy", "3"}};
  EXPECT_EQ(set.var_sets[set.records[1].vars], expected);
  EXPECT_EQ(set.records[0].vars, 0);
  EXPECT_EQ(set.records[0].box.center, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(set.records[0].box.wlh, Eigen::Vector3d(1.9, 4.5, 1.6));
}

TEST(Predictions, FormatRoundTripsBitForBit) {
  const sot::Box box = sot::Box::from_yaw({1203.123456789012, -877.000001, 0.987654321}, {1.93, 4.61, 1.72}, 2.7182818);
  const std::string line = format_prediction_jsonl({"t", "v"}, {{"cues", "on"}, {"lambda", "120"}}, *sot::Token::parse(kT),
                                                   *sot::Token::parse(kS), box, 12);
  const PredictionSet set = parse_predictions_jsonl(line, "p.jsonl", "d");
  ASSERT_EQ(set.records.size(), 1u);
  const auto& b = set.records[0].box;
  EXPECT_EQ(b.center, box.center);
  EXPECT_EQ(b.wlh, box.wlh);
  EXPECT_EQ(b.orientation.coeffs(), box.orientation.coeffs());
  EXPECT_EQ(set.var_sets[set.records[0].vars], (VarSet{{"cues", "on"}, {"lambda", "120"}}));
}

TEST(Predictions, BadJsonLinesNameTheLine) {
  EXPECT_EQ(error_jsonl(record() + "\n" + record(",\"score\":0.9")), "p.jsonl: line 2: unknown field 'score'");
  EXPECT_EQ(error_jsonl(record("", "[1.9,0,1.6]")), "p.jsonl: line 1: size [w, l, h] has a value <= 0 (degenerate box)");
  EXPECT_EQ(error_jsonl(record("", "[1.9,4.5]")), "p.jsonl: line 1: field 'size' must be an array of 3 numbers");
  EXPECT_EQ(error_jsonl(std::string(1, '\n').append(record("", "[1.9,NaN,1.6]"))).substr(0, 33), "p.jsonl: line 2: malformed JSON: ");
  EXPECT_EQ(error_jsonl(record(",\"tracker\":\"a\",\"tracker\":\"b\"")), "p.jsonl: line 1: field 'tracker' appears twice");
  EXPECT_EQ(error_jsonl(record(",\"yaw\":0.5")), "p.jsonl: line 1: give exactly one of 'rotation' [w, x, y, z] and 'yaw'");
  EXPECT_EQ(error_jsonl("{\"tracklet_token\":\"xyz\"}"), "p.jsonl: line 1: field 'tracklet_token' is not a 32-hex token: 'xyz'");
  EXPECT_EQ(error_jsonl(record() + " 5").substr(0, 33), "p.jsonl: line 1: malformed JSON: ");
  std::string bad_rot = record();
  bad_rot.replace(bad_rot.find("[1,0,0,0]"), 9, "[2,0,0,0]");
  EXPECT_EQ(error_jsonl(bad_rot), "p.jsonl: line 1: rotation is not a finite unit quaternion [w, x, y, z]");
  std::string no_sample = record();
  no_sample.replace(no_sample.find("\"sample_token\""), 14, "\"sample\"");
  EXPECT_EQ(error_jsonl(no_sample), "p.jsonl: line 1: unknown field 'sample'");
}

TEST(Predictions, ParsesCsv) {
  std::string text = "tracker,variant,tracklet_token,sample_token,x,y,z,w,l,h,yaw,num_points_with_cues,var.cues\n";
  text.append("\"M2Track, +VC\",,").append(kT).append(",").append(kS).append(",1,2,3,1.9,4.5,1.6,0.5,,on\r\n");
  text.append("P2P,,").append(kT).append(",").append(kS).append(",1,2,3,1.9,4.5,1.6,-0.5,40,\n");
  const PredictionSet set = parse_predictions_csv(text, "p.csv", "d");
  ASSERT_EQ(set.records.size(), 2u);
  EXPECT_EQ(set.runs[set.records[0].run].tracker, "M2Track, +VC");
  EXPECT_NEAR(set.records[0].box.yaw(), 0.5, 1e-15);
  EXPECT_EQ(set.var_sets[set.records[0].vars], (VarSet{{"cues", "on"}}));
  EXPECT_EQ(set.records[1].vars, 0);
  EXPECT_EQ(set.records[1].num_points_with_cues, 40);
  EXPECT_EQ(set.records[1].line, 3);
}

TEST(Predictions, BadCsvNamesTheLine) {
  const std::string header = "tracklet_token,sample_token,x,y,z,w,l,h,qw,qx,qy,qz\n";
  const std::string good = kT + "," + kS + ",1,2,3,1.9,4.5,1.6,1,0,0,0\n";
  EXPECT_EQ(error_csv(header + good), "no error");
  EXPECT_EQ(error_csv("tracklet_token,sample_token,x,y,z,w,l,h,qw,qx,qy,qz,score\n"),
            "p.csv: line 1 (header): unknown column 'score'");
  EXPECT_EQ(error_csv(header + good + kT + "," + kS + ",1,2,nan,1.9,4.5,1.6,1,0,0,0\n"),
            "p.csv: line 3: column 'z' is not finite");
  EXPECT_EQ(error_csv(header + kT + "," + kS + ",1,2,3,1.9,4.5\n"), "p.csv: line 2: has 7 fields, the header has 12");
  EXPECT_EQ(error_csv(header + kT + "," + kS + ",1,2,3,1.9,4.5,abc,1,0,0,0\n"),
            "p.csv: line 2: column 'h' is not a number: 'abc'");
  EXPECT_EQ(error_csv("tracklet_token,sample_token,x,y,z,w,l,h\n"),
            "p.csv: line 1 (header): give either the columns qw, qx, qy, qz or the column yaw");
}

}  // namespace

// Tracker records: both formats, round trip, and every bad-input message naming the line.
#include <gtest/gtest.h>

#include "src/contracts/records.hpp"
#include <array>
#include <cstdio>
#include <stdexcept>

#include "src/core/error.hpp"
#include "src/core/transform.hpp"
#include "tests/support/input_error.hpp"

namespace {

using namespace sot::contracts;

const std::string kT = "0123456789abcdef0123456789abcdef";
const std::string kS = "fedcba9876543210fedcba9876543210";

std::string record(const std::string& extra = "", const std::string& size = "[1.9,4.5,1.6]") {
  return "{\"tracklet_token\":\"" + kT + "\",\"sample_token\":\"" + kS +
         "\",\"translation\":[1,2,3],\"size\":" + size + ",\"rotation\":[1,0,0,0]" + extra + "}";
}

std::string error_jsonl(const std::string& text) {
  return sot::testing::input_error_of([&] { parse_records_jsonl(text, "p.jsonl", "default"); });
}

std::string error_csv(const std::string& text) {
  return sot::testing::input_error_of([&] { parse_records_csv(text, "p.csv", "default"); });
}

TEST(Records, ParsesJsonLinesWithRunsAndVariables) {
  const std::string text = record() + "\n\n" +
                           record(",\"tracker\":\"MVCTrack\",\"variant\":\"s3\",\"vars\":{\"strategy\":3,\"cues\":\"on\","
                                  "\"lambda\":120.5,\"gt_crop\":false},\"num_points_with_cues\":77") +
                           "\n";
  const TrackRecordSet set = parse_records_jsonl(text, "p.jsonl", "default");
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

TEST(Records, FormatRoundTripsBitForBit) {
  const sot::Box box = sot::Box::from_yaw({1203.123456789012, -877.000001, 0.987654321}, {1.93, 4.61, 1.72}, 2.7182818);
  const std::string line = format_record_jsonl({{"t", "v"}, {{"cues", "on"}, {"lambda", "120"}}, *sot::Token::parse(kT),
                                                *sot::Token::parse(kS), box, 12});
  const TrackRecordSet set = parse_records_jsonl(line, "p.jsonl", "d");
  ASSERT_EQ(set.records.size(), 1u);
  const auto& b = set.records[0].box;
  EXPECT_EQ(b.center, box.center);
  EXPECT_EQ(b.wlh, box.wlh);
  EXPECT_EQ(b.orientation.coeffs(), box.orientation.coeffs());
  EXPECT_EQ(set.var_sets[set.records[0].vars], (VarSet{{"cues", "on"}, {"lambda", "120"}}));
}

TEST(Records, BadJsonLinesNameTheLine) {
  EXPECT_EQ(error_jsonl(record() + "\n" + record(",\"score\":0.9")), "p.jsonl: line 2: unknown field \"score\"");
  EXPECT_EQ(error_jsonl(record("", "[1.9,0,1.6]")), "p.jsonl: line 1: size [w, l, h] has a value <= 0 (degenerate box)");
  EXPECT_EQ(error_jsonl(record("", "[1.9,4.5]")), "p.jsonl: line 1: field 'size' must be an array of 3 numbers");
  EXPECT_EQ(error_jsonl(std::string(1, '\n').append(record("", "[1.9,NaN,1.6]"))).substr(0, 33), "p.jsonl: line 2: malformed JSON: ");
  EXPECT_EQ(error_jsonl(record(",\"tracker\":\"a\",\"tracker\":\"b\"")), "p.jsonl: line 1: field 'tracker' appears twice");
  EXPECT_EQ(error_jsonl(record(",\"yaw\":0.5")), "p.jsonl: line 1: give exactly one of 'rotation' [w, x, y, z] and 'yaw'");
  EXPECT_EQ(error_jsonl("{\"tracklet_token\":\"xyz\"}"), "p.jsonl: line 1: field 'tracklet_token' is not a 32-hex token: \"xyz\"");
  EXPECT_EQ(error_jsonl(record() + " 5").substr(0, 33), "p.jsonl: line 1: malformed JSON: ");
  std::string bad_rot = record();
  bad_rot.replace(bad_rot.find("[1,0,0,0]"), 9, "[2,0,0,0]");
  EXPECT_EQ(error_jsonl(bad_rot), "p.jsonl: line 1: rotation is not a finite unit quaternion [w, x, y, z]");
  std::string no_sample = record();
  no_sample.replace(no_sample.find("\"sample_token\""), 14, "\"sample\"");
  EXPECT_EQ(error_jsonl(no_sample), "p.jsonl: line 1: unknown field \"sample\"");
}

TEST(Records, ParsesCsv) {
  std::string text = "tracker,variant,tracklet_token,sample_token,x,y,z,w,l,h,yaw,num_points_with_cues,var.cues\n";
  text.append("\"M2Track, +VC\",,").append(kT).append(",").append(kS).append(",1,2,3,1.9,4.5,1.6,0.5,,on\r\n");
  text.append("P2P,,").append(kT).append(",").append(kS).append(",1,2,3,1.9,4.5,1.6,-0.5,40,\n");
  const TrackRecordSet set = parse_records_csv(text, "p.csv", "d");
  ASSERT_EQ(set.records.size(), 2u);
  EXPECT_EQ(set.runs[set.records[0].run].tracker, "M2Track, +VC");
  EXPECT_NEAR(set.records[0].box.yaw(), 0.5, 1e-15);
  EXPECT_EQ(set.var_sets[set.records[0].vars], (VarSet{{"cues", "on"}}));
  EXPECT_EQ(set.records[1].vars, 0);
  EXPECT_EQ(set.records[1].num_points_with_cues, 40);
  EXPECT_EQ(set.records[1].line, 3);
}

TEST(Records, BadCsvNamesTheLine) {
  const std::string header = "tracklet_token,sample_token,x,y,z,w,l,h,qw,qx,qy,qz\n";
  const std::string good = kT + "," + kS + ",1,2,3,1.9,4.5,1.6,1,0,0,0\n";
  EXPECT_EQ(error_csv(header + good), sot::testing::kNoError);
  EXPECT_EQ(error_csv("tracklet_token,sample_token,x,y,z,w,l,h,qw,qx,qy,qz,score\n"),
            "p.csv: line 1 (header): unknown column \"score\"");
  EXPECT_EQ(error_csv(header + good + kT + "," + kS + ",1,2,nan,1.9,4.5,1.6,1,0,0,0\n"),
            "p.csv: line 3: column 'z' is not finite");
  EXPECT_EQ(error_csv(header + kT + "," + kS + ",1,2,3,1.9,4.5\n"), "p.csv: line 2: has 7 fields, the header has 12");
  EXPECT_EQ(error_csv(header + kT + "," + kS + ",1,2,3,1.9,4.5,abc,1,0,0,0\n"),
            "p.csv: line 2: column 'h' is not a number: \"abc\"");
  EXPECT_EQ(error_csv("tracklet_token,sample_token,x,y,z,w,l,h\n"),
            "p.csv: line 1 (header): give either the columns qw, qx, qy, qz or the column yaw");
}


TEST(Records, CsvWriterRoundTripsBitForBit) {
  const sot::Box box = sot::Box::from_yaw({1203.123456789012, -877.000001, 0.987654321}, {1.93, 4.61, 1.72}, -2.7182818);
  const std::vector<std::string> names{"cues", "lambda", "masks"};  // a value that needs CSV quoting
  TrackRecordOut out{{"M2Track, +VC", "s1"}, {{"cues", "on"}, {"lambda", "120"}, {"masks", "coco:/data/a \"b\", c.json"}}, *sot::Token::parse(kT),
                     *sot::Token::parse(kS), box, 7};
  TrackRecordOut plain{{"P2P", ""}, {}, *sot::Token::parse(kT), *sot::Token::parse(kS), box, -1};
  const std::string text = csv_header(names) + "\n" + format_record_csv(out, names) + "\n" + format_record_csv(plain, names) + "\n";
  const TrackRecordSet set = parse_records_csv(text, "p.csv", "d");
  ASSERT_EQ(set.records.size(), 2u);
  EXPECT_EQ(set.runs[set.records[0].run], out.run);
  EXPECT_EQ(set.runs[set.records[1].run], plain.run);
  for (const auto& r : set.records) {
    EXPECT_EQ(r.box.center, box.center);
    EXPECT_EQ(r.box.wlh, box.wlh);
    EXPECT_EQ(r.box.orientation.coeffs(), box.orientation.coeffs());
  }
  EXPECT_EQ(set.var_sets[set.records[0].vars], out.vars);
  EXPECT_EQ(set.records[0].num_points_with_cues, 7);
  EXPECT_EQ(set.records[1].num_points_with_cues, -1);
  EXPECT_EQ(set.records[1].vars, 0);
  EXPECT_THROW(format_record_csv(out, {"cues"}), std::invalid_argument);  // lambda has no column
}

// An empty variable value is a value: written as a quoted empty cell, it reads back set to "",
// while an unquoted empty cell stays "not set".
TEST(Records, CsvEmptyVariableValueIsNotAnUnsetVariable) {
  const sot::Box box = sot::Box::from_yaw({1.0, 2.0, 0.5}, {1.9, 4.6, 1.7}, 0.3);
  const std::vector<std::string> names{"note"};
  TrackRecordOut empty{{"T", ""}, {{"note", ""}}, *sot::Token::parse(kT), *sot::Token::parse(kS), box, -1};
  TrackRecordOut unset{{"T", "b"}, {}, *sot::Token::parse(kT), *sot::Token::parse(kS), box, -1};
  const std::string text = csv_header(names) + "\n" + format_record_csv(empty, names) + "\n" + format_record_csv(unset, names) + "\n";
  const TrackRecordSet set = parse_records_csv(text, "p.csv", "d");
  ASSERT_EQ(set.records.size(), 2u);
  EXPECT_EQ(set.var_sets[set.records[0].vars], empty.vars);
  EXPECT_EQ(set.records[1].vars, 0);
}

// A file without records is an error naming the file, never an empty result.
TEST(Records, FileWithoutRecordsIsAnError) {
  EXPECT_EQ(error_jsonl(""), "p.jsonl: no records: the file is empty (a tracker that wrote nothing is not a result)");
  EXPECT_EQ(error_jsonl("\n  \n"), "p.jsonl: no records: the file has only blank lines (a tracker that wrote nothing is not a result)");
  EXPECT_EQ(error_csv(""), "p.csv: no records: the file is empty (a tracker that wrote nothing is not a result)");
  EXPECT_EQ(error_csv("tracklet_token,sample_token,x,y,z,w,l,h,yaw\n\n"),
            "p.csv: no records: the file has only a header (a tracker that wrote nothing is not a result)");
}

// The cue point count has the same bounds in both formats, compared before any conversion.
TEST(Records, CuePointCountsAreBoundedInBothFormats) {
  const std::string header = "tracklet_token,sample_token,x,y,z,w,l,h,yaw,num_points_with_cues\n";
  const std::string row = kT + "," + kS + ",1,2,3,1.9,4.5,1.6,0,";
  const std::string bound = "num_points_with_cues must be an integer in 0..100000000";
  for (const std::string bad : {"3e9", "1e20", "-1", "40.5", "100000001", "2147483648"}) {
    EXPECT_EQ(error_csv(header + row + bad + "\n"), "p.csv: line 2: " + bound) << bad;
    EXPECT_EQ(error_jsonl(record(",\"num_points_with_cues\":" + bad)), "p.jsonl: line 1: " + bound) << bad;
  }
  EXPECT_EQ(parse_records_csv(header + row + "100000000\n", "p.csv", "d").records[0].num_points_with_cues, 100000000);
  EXPECT_EQ(parse_records_jsonl(record(",\"num_points_with_cues\":1e8"), "p.jsonl", "d").records[0].num_points_with_cues, 100000000);
  EXPECT_EQ(parse_records_csv(header + row + "0\n", "p.csv", "d").records[0].num_points_with_cues, 0);
}

// A control character in a name would break the Markdown row and the CSV / LaTeX comments.
TEST(Records, ControlCharactersInNamesAreRejectedWithTheLine) {
  EXPECT_EQ(error_jsonl(record() + "\n" + record(",\"tracker\":\"MVC\\nTrack\"")),
            "p.jsonl: line 2: field 'tracker' contains a control character (byte 3): \"MVC\\nTrack\"");
  EXPECT_EQ(error_jsonl(record(",\"variant\":\"a\\u0007\"")), "p.jsonl: line 1: field 'variant' contains a control character (byte 1): \"a\\x07\"");
  EXPECT_EQ(error_jsonl(record(",\"vars\":{\"cu\\tes\":\"on\"}")),
            "p.jsonl: line 1: field 'vars name' contains a control character (byte 2): \"cu\\tes\"");
  EXPECT_EQ(error_jsonl(record(",\"vars\":{\"cues\":\"o\\rn\"}")),
            "p.jsonl: line 1: field 'vars.cues' contains a control character (byte 1): \"o\\rn\"");
  const std::string header = "tracker,tracklet_token,sample_token,x,y,z,w,l,h,yaw\n";
  EXPECT_EQ(error_csv(header + "a\tb," + kT + "," + kS + ",1,2,3,1.9,4.5,1.6,0\n"),
            "p.csv: line 2: field 'tracker' contains a control character (byte 1): \"a\\tb\"");
  EXPECT_EQ(error_csv(header + "\"a\x7f\"," + kT + "," + kS + ",1,2,3,1.9,4.5,1.6,0\n"),
            "p.csv: line 2: field 'tracker' contains a control character (byte 1): \"a\\x7f\"");
}

// Run labels follow the one label rule (contracts::label_problem, as the experiment configs'):
// at most 64 bytes; variable names and values at most 256. The error says the limit.
TEST(Records, LabelsAreAtMost64BytesAndVariablesAtMost256) {
  const std::string ok(64, 'n'), long_label(65, 'n'), ok_var(256, 'n'), long_var(257, 'n');
  EXPECT_EQ(parse_records_jsonl(record(",\"tracker\":\"" + ok + "\""), "p.jsonl", "d").runs[0].tracker, ok);
  const std::string msg = error_jsonl(record(",\"tracker\":\"" + long_label + "\""));
  EXPECT_EQ(msg.substr(0, msg.find(": \"")), "p.jsonl: line 1: field 'tracker' is 65 bytes long, the limit is 64");
  EXPECT_LT(msg.size(), 200u);
  const std::string csv = error_csv("variant,tracklet_token,sample_token,x,y,z,w,l,h,yaw\n" + long_label + "," + kT + "," + kS +
                                    ",1,2,3,1.9,4.5,1.6,0\n");
  EXPECT_EQ(csv.substr(0, csv.find(": \"")), "p.csv: line 2: field 'variant' is 65 bytes long, the limit is 64");
  EXPECT_EQ(parse_records_jsonl(record(",\"vars\":{\"cues\":\"" + ok_var + "\"}"), "p.jsonl", "d").var_sets.size(), 2u);
  const std::string var = error_jsonl(record(",\"vars\":{\"cues\":\"" + long_var + "\"}"));
  EXPECT_EQ(var.substr(0, var.find(": \"")), "p.jsonl: line 1: field 'vars.cues' is 257 bytes long, the limit is 256");
  EXPECT_NE(var.find("...\" (257 bytes)"), std::string::npos) << var;
}

TEST(Records, LabelsHoldNoRowSyntax) {
  // {as written in the JSON line, the label}
  const std::pair<std::string, std::string> bad[] = {{"a/b", "a/b"}, {"a [b]", "a [b]"}, {"a]", "a]"}, {"say \\\"hi\\\"", "say \"hi\""},
                                                     {"back\\\\slash", "back\\slash"}, {" lead", " lead"}, {"trail ", "trail "}};
  for (const auto& [written, label] : bad) {
    const std::string msg = error_jsonl(record(",\"tracker\":\"" + written + "\""));
    EXPECT_EQ(msg.rfind("p.jsonl: line 1: field 'tracker' ", 0), 0u) << label << ": " << msg;
    EXPECT_FALSE(sot::contracts::label_problem(label).empty()) << label;
  }
  EXPECT_EQ(sot::contracts::label_problem("M2Track, +VC (ours)"), "");
  EXPECT_EQ(parse_records_jsonl(record(",\"tracker\":\"my tracker\""), "p.jsonl", "d").runs[0].tracker, "my tracker");
}

// Values echoed in errors are cut and escaped (a binary header stays one printable line).
TEST(Records, ErrorsEscapeAndCutTheValuesTheyEcho) {
  const std::string binary = std::string("\x01\x02\xff\x1b[31m", 8) + std::string(1000, 'A');
  const std::string msg = error_csv(binary + ",tracklet_token\n");
  EXPECT_EQ(msg.rfind("p.csv: line 1 (header): unknown column \"\\x01\\x02\\xff\\x1b[31mAAA", 0), 0u) << msg;
  EXPECT_NE(msg.find("...\" (1008 bytes)"), std::string::npos) << msg;
  EXPECT_LT(msg.size(), 160u);
  for (const char c : msg) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << static_cast<int>(c);
  // A huge token is cut too.
  const std::string tok = error_jsonl("{\"tracklet_token\":\"" + std::string(1000000, 'x') + "\"}");
  EXPECT_LT(tok.size(), 200u);
  EXPECT_NE(tok.find("(1000000 bytes)"), std::string::npos);
  // The header is named by its own line, after blank lines.
  EXPECT_EQ(error_csv("\n\nnope\n"), "p.csv: line 3 (header): unknown column \"nope\"");
}

// A near-unit quaternion (|norm - 1| <= 1e-12) is kept bit for bit, another one is normalised,
// by the one rule the ground-truth path uses (sot::box_rotation_wxyz).
TEST(Records, RotationFollowsTheGroundTruthRule) {
  const std::array<double, 4> near{0.70710678118655, 0.0, 0.0, 0.70710678118655};  // norm 1 + 5e-15
  const std::array<double, 4> far{0.7071068, 0.0, 0.0, 0.7071068};                  // norm 1 + 3.5e-8
  for (const auto& q : {near, far}) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "[%.17g,%.17g,%.17g,%.17g]", q[0], q[1], q[2], q[3]);
    std::string line = record();
    line.replace(line.find("[1,0,0,0]"), 9, buf);
    const auto jsonl = parse_records_jsonl(line, "p.jsonl", "d").records[0].box.orientation;
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g", q[0], q[1], q[2], q[3]);
    const auto csv = parse_records_csv("tracklet_token,sample_token,x,y,z,w,l,h,qw,qx,qy,qz\n" + kT + "," + kS +
                                           ",1,2,3,1.9,4.5,1.6," + buf + "\n", "p.csv", "d").records[0].box.orientation;
    EXPECT_EQ(jsonl.coeffs(), sot::box_rotation_wxyz(q).coeffs());
    EXPECT_EQ(csv.coeffs(), sot::box_rotation_wxyz(q).coeffs());
  }
  EXPECT_EQ(sot::box_rotation_wxyz(near).w(), near[0]);  // kept
  EXPECT_NE(sot::box_rotation_wxyz(far).w(), far[0]);    // normalised
  // Idempotent: the normalised quaternion is kept on a second read.
  const auto once = sot::box_rotation_wxyz(far);
  EXPECT_EQ(sot::box_rotation_wxyz(sot::to_wxyz(once)).coeffs(), once.coeffs());
}

}  // namespace

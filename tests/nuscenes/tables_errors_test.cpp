// Bad table files: each case gives one exact InputError naming the file, the record and the
// field, the same for every chunk size and thread count.
#include <gtest/gtest.h>

#include "src/core/error.hpp"
#include "tests/nuscenes/tables_fixture.hpp"

namespace sot::nuscenes {
namespace {

class TablesErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    tables_ = testing::make_tables(21);
    resolve_links(tables_);
    write_tables(tables_, dir_.str(), "v1.0-mini");
  }

  std::filesystem::path file(const std::string& table) const { return dir_.path() / "v1.0-mini" / (table + ".json"); }
  std::string prefix(const std::string& table) const { return file(table).string() + ": "; }
  std::string text(const std::string& table) const { return testing::read_text(file(table)); }

  /// The load error, checked to be the same with one-record chunks on one and two threads.
  std::string load_error() const {
    const std::string error = testing::error_of([&] { load_tables(dir_.str(), "v1.0-mini"); });
    for (int threads : {1, 2}) {
      LoadOptions options;
      options.threads = threads;
      options.chunk_bytes = 1;
      EXPECT_EQ(testing::error_of([&] { load_tables(dir_.str(), "v1.0-mini", options); }), error)
          << "threads " << threads;
    }
    return error;
  }

  Tables tables_;
  testing::ScratchDir dir_{"errors"};
};

std::string tok(const Token& t) { return t.str(); }

/// The text of an ego_pose record up to the first number of its rotation, as the fixture writes it.
std::string rotation_head(const EgoPose& e) {
  return "\"token\": \"" + tok(e.token) + "\",\n\"timestamp\": " + std::to_string(e.timestamp) + ",\n\"rotation\": [\n";
}

TEST_F(TablesErrors, MissingTableFileAndFolder) {
  std::filesystem::remove(file("sample"));
  EXPECT_EQ(load_error(), prefix("sample") + "table file not found");
  EXPECT_EQ(testing::error_of([&] { load_tables(dir_.str(), "v1.0-nope"); }),
            (dir_.path() / "v1.0-nope").string() +
                ": table folder not found (expected <dataroot>/<version>/ with the devkit's .json tables)");
}

TEST_F(TablesErrors, MalformedJson) {
  const Sample& s = tables_.sample[1];
  testing::edit_file(file("sample"), "\"token\": \"" + tok(s.token) + "\",\n\"timestamp\": ",
                     "\"token\": \"" + tok(s.token) + "\",\n\"timestamp\" ");
  EXPECT_EQ(load_error(), prefix("sample") + "token " + tok(s.token) + ": malformed JSON after field \"token\"");
}

TEST_F(TablesErrors, StructuralErrors) {
  testing::write_text(file("log"), "{}");
  EXPECT_EQ(load_error(), prefix("log") + "malformed JSON at byte 0: a table must be a JSON array, found '{'");
  testing::write_text(file("log"), "");
  EXPECT_EQ(load_error(), prefix("log") + "malformed JSON: the file is empty, expected a JSON array");
  testing::write_text(file("log"), "[{\"a\": [1}]");
  EXPECT_EQ(load_error(), prefix("log") + "record 0: malformed JSON at byte 9: mismatched '}'");
  const std::string one = "[{\"token\": \"" + tok(tables_.log[0].token) +
                          "\", \"logfile\": \"\", \"vehicle\": \"\", \"date_captured\": \"\", \"location\": \"\"}";
  testing::write_text(file("log"), one + " {}]");
  EXPECT_EQ(load_error(), prefix("log") + "record 1: malformed JSON at byte " + std::to_string(one.size() + 1) +
                              ": expected ',' or ']' before the record, found '{'");
  testing::write_text(file("log"), "[1]");
  EXPECT_EQ(load_error(), prefix("log") + "record 0: malformed JSON at byte 1: expected a JSON object, found '1'");
  testing::write_text(file("log"), "[{\"token\": \"\\u00zz\"}]");
  EXPECT_EQ(load_error(), prefix("log") + "record 0: field \"token\": malformed token \"\\u00zz\" (expected 32 hex digits)");
  testing::write_text(file("log"), "[{\"token\": \"" + tok(tables_.log[0].token) + "\", \"logfile\": \"\\u00zz\"}]");
  EXPECT_EQ(load_error(), prefix("log") + "token " + tok(tables_.log[0].token) + ": field \"logfile\": malformed JSON");
  testing::write_text(file("log"), "[{\"token\": \"\xff\"}]");
  EXPECT_EQ(load_error(), prefix("log") + "record 0: malformed JSON (invalid UTF-8)");
}

TEST_F(TablesErrors, ContentAfterTheTable) {
  const std::string original = text("sensor");
  testing::write_text(file("sensor"), original + "\n x");
  EXPECT_EQ(load_error(), prefix("sensor") + "malformed JSON at byte " + std::to_string(original.size() + 2) +
                              ": content after the end of the table ('x')");
}

TEST_F(TablesErrors, TruncatedFile) {
  const std::string original = text("sample");
  const std::size_t third = original.find("\"token\": \"" + tok(tables_.sample[2].token));
  testing::write_text(file("sample"), original.substr(0, third + 40));
  EXPECT_EQ(load_error(), prefix("sample") + "record 2: truncated JSON: the file ends inside the record");
  testing::write_text(file("sample"), original.substr(0, original.size() - 2));
  EXPECT_EQ(load_error(), prefix("sample") + "truncated JSON: the file ends before the closing ']' of the table");
}

TEST_F(TablesErrors, MissingField) {
  const Sample& s = tables_.sample[1];
  testing::edit_file(file("sample"), "\"timestamp\": " + std::to_string(s.timestamp) + ",\n", "");
  EXPECT_EQ(load_error(), prefix("sample") + "token " + tok(s.token) + ": field \"timestamp\": missing");
}

TEST_F(TablesErrors, WrongType) {
  const Sample& s = tables_.sample[1];
  testing::edit_file(file("sample"), "\"timestamp\": " + std::to_string(s.timestamp),
                     "\"timestamp\": \"" + std::to_string(s.timestamp) + "\"");
  EXPECT_EQ(load_error(), prefix("sample") + "token " + tok(s.token) + ": field \"timestamp\": expected an integer, found a string");
}

TEST_F(TablesErrors, WrongTypeBeforeTheTokenStillNamesTheToken) {
  const Sample& s = tables_.sample[1];
  testing::edit_file(file("sample"), "\"token\": \"" + tok(s.token) + "\",\n\"timestamp\": " + std::to_string(s.timestamp),
                     "\"timestamp\": 1.5,\n\"token\": \"" + tok(s.token) + "\"");
  EXPECT_EQ(load_error(), prefix("sample") + "token " + tok(s.token) +
                              ": field \"timestamp\": expected an integer, found a number that is not a 64-bit integer");
}

TEST_F(TablesErrors, WrongArrayShapes) {
  const EgoPose& e = tables_.ego_pose[2];
  const std::string head = rotation_head(e);
  testing::edit_file(file("ego_pose"), head, head + "1.0,\n");
  EXPECT_EQ(load_error(), prefix("ego_pose") + "token " + tok(e.token) +
                              ": field \"rotation\": expected an array of 4 numbers, found more");
  testing::edit_file(file("ego_pose"), head + "1.0,\n", head + "true,\n");
  EXPECT_EQ(load_error(),
            prefix("ego_pose") + "token " + tok(e.token) + ": field \"rotation\": expected a number, found a boolean");

  const CalibratedSensor& c = tables_.calibrated_sensor[1];
  ASSERT_TRUE(c.camera_intrinsic.has_value());
  const std::string original = text("calibrated_sensor");
  const std::size_t at = original.find("\"camera_intrinsic\": [\n[\n", original.find(tok(c.token)));
  std::string edited = original;
  edited.insert(at + 24, "7,\n");
  testing::write_text(file("calibrated_sensor"), edited);
  EXPECT_EQ(load_error(), prefix("calibrated_sensor") + "token " + tok(c.token) +
                              ": field \"camera_intrinsic\": expected [] or a 3x3 matrix, found a row of more than 3");
  edited = original;
  edited.replace(at, 24, "\"camera_intrinsic\": 5,\n\"x\": [\n[\n");
  testing::write_text(file("calibrated_sensor"), edited);
  EXPECT_EQ(load_error(), prefix("calibrated_sensor") + "token " + tok(c.token) +
                              ": field \"camera_intrinsic\": expected an array, found a number");
}

TEST_F(TablesErrors, BadTokens) {
  const Sample& s = tables_.sample[1];
  testing::edit_file(file("sample"), "\"token\": \"" + tok(s.token) + "\"", "\"token\": \"xyz\"");
  EXPECT_EQ(load_error(), prefix("sample") + "record 1: field \"token\": malformed token \"xyz\" (expected 32 hex digits)");
  testing::edit_file(file("sample"), "\"token\": \"xyz\"", "\"token\": \"" + tok(s.token) + "\"");

  const SampleAnnotation& a = tables_.sample_annotation[3];
  const std::string bad = "0123456789abcdef0123456789abcdeg";
  const std::string head = "\"token\": \"" + tok(a.token) + "\",\n\"sample_token\": \"" + tok(a.sample_token) + "\",\n";
  testing::edit_file(file("sample_annotation"), head + "\"instance_token\": \"" + tok(a.instance_token) + "\"",
                     head + "\"instance_token\": \"" + bad + "\"");
  EXPECT_EQ(load_error(), prefix("sample_annotation") + "token " + tok(a.token) + ": field \"instance_token\": malformed token \"" +
                              bad + "\" (expected 32 hex digits)");
  testing::edit_file(file("sample_annotation"), head + "\"instance_token\": \"" + bad + "\"",
                     head + "\"instance_token\": \"\"");
  EXPECT_EQ(load_error(), prefix("sample_annotation") + "token " + tok(a.token) + ": field \"instance_token\": empty token");
}

TEST_F(TablesErrors, DanglingLinks) {
  const SampleAnnotation& a = tables_.sample_annotation[4];
  const Token nowhere = make_token("nowhere", 3);
  const std::string head = "\"token\": \"" + tok(a.token) + "\",\n\"sample_token\": \"" + tok(a.sample_token) + "\",\n";
  testing::edit_file(file("sample_annotation"), head + "\"instance_token\": \"" + tok(a.instance_token) + "\"",
                     head + "\"instance_token\": \"" + tok(nowhere) + "\"");
  EXPECT_EQ(load_error(), prefix("sample_annotation") + "token " + tok(a.token) +
                              ": field \"instance_token\": dangling link to instance \"" + tok(nowhere) + "\"");
}

TEST_F(TablesErrors, DanglingAttributeAndVisibility) {
  std::size_t k = 0;
  while (tables_.sample_annotation[k].attribute_tokens.empty()) ++k;
  const SampleAnnotation& a = tables_.sample_annotation[k];
  const Token nowhere = make_token("nowhere", 4);
  testing::edit_file(file("sample_annotation"), "\"attribute_tokens\": [\n\"" + tok(a.attribute_tokens[0]),
                     "\"attribute_tokens\": [\n\"" + tok(nowhere));
  EXPECT_EQ(load_error(), prefix("sample_annotation") + "token " + tok(a.token) +
                              ": field \"attribute_tokens\": dangling link to attribute \"" + tok(nowhere) + "\"");
  std::filesystem::copy_file(file("attribute"), file("attribute").string() + ".kept");
  std::filesystem::remove(file("attribute"));  // a missing table holds no attribute: still an error
  EXPECT_EQ(load_error(), prefix("sample_annotation") + "token " + tok(a.token) +
                              ": field \"attribute_tokens\": dangling link to attribute \"" + tok(nowhere) +
                              "\" (attribute.json is missing or empty)");
  std::filesystem::rename(file("attribute").string() + ".kept", file("attribute"));
  testing::edit_file(file("sample_annotation"), "\"attribute_tokens\": [\n\"" + tok(nowhere),
                     "\"attribute_tokens\": [\n\"" + tok(a.attribute_tokens[0]));

  std::size_t v = 0;
  while (tables_.sample_annotation[v].visibility_token.empty()) ++v;
  const SampleAnnotation& b = tables_.sample_annotation[v];
  testing::edit_file(file("sample_annotation"),
                     "\"token\": \"" + tok(b.token) + "\",\n\"sample_token\": \"" + tok(b.sample_token) +
                         "\",\n\"instance_token\": \"" + tok(b.instance_token) + "\",\n\"visibility_token\": \"" +
                         b.visibility_token + "\"",
                     "\"token\": \"" + tok(b.token) + "\",\n\"sample_token\": \"" + tok(b.sample_token) +
                         "\",\n\"instance_token\": \"" + tok(b.instance_token) + "\",\n\"visibility_token\": \"7\"");
  EXPECT_EQ(load_error(), prefix("sample_annotation") + "token " + tok(b.token) +
                              ": field \"visibility_token\": dangling link to visibility \"7\"");
}

TEST_F(TablesErrors, DuplicateToken) {
  const Sample& s1 = tables_.sample[1];
  const Sample& s2 = tables_.sample[2];
  testing::edit_file(file("sample"), "\"token\": \"" + tok(s2.token) + "\"", "\"token\": \"" + tok(s1.token) + "\"");
  EXPECT_EQ(load_error(), prefix("sample") + "token " + tok(s1.token) + ": field \"token\": duplicate token (records 1 and 2)");
}

TEST_F(TablesErrors, NonFiniteNumber) {
  const EgoPose& e = tables_.ego_pose[0];
  const std::string head = rotation_head(e);
  testing::edit_file(file("ego_pose"), head, head + "1e999,\n");
  EXPECT_EQ(load_error(), prefix("ego_pose") + "token " + tok(e.token) +
                              ": field \"rotation\": invalid number (malformed, or too large to be finite)");
}

TEST_F(TablesErrors, FirstErrorInFileOrderWins) {
  // Two bad records far apart (different chunks with small chunk sizes): the first is named.
  const Sample& s1 = tables_.sample[1];
  const Sample& s9 = tables_.sample[9];
  testing::edit_file(file("sample"), "\"scene_token\": \"" + tok(s9.scene_token) + "\"\n}", "\"scene_token\": 5\n}");
  std::string t = text("sample");
  const std::size_t at = t.find("\"timestamp\": " + std::to_string(s1.timestamp));
  t.replace(at, 13, "\"timestamp\": 0");
  testing::write_text(file("sample"), t);
  EXPECT_EQ(load_error(), prefix("sample") + "token " + tok(s1.token) +
                              ": field \"timestamp\": invalid number (malformed, or too large to be finite)");
  // Errors in two tables: the first table of the Tables struct is named.
  testing::write_text(file("category"), "[x]");
  EXPECT_EQ(load_error(), prefix("sample") + "token " + tok(s1.token) +
                              ": field \"timestamp\": invalid number (malformed, or too large to be finite)");
  testing::write_text(file("log"), "[x]");
  EXPECT_EQ(load_error(), prefix("log") + "record 0: malformed JSON at byte 1: expected a JSON object, found 'x'");
}

TEST_F(TablesErrors, WriterRejectsNonFiniteNumbers) {
  Tables t = tables_;
  t.ego_pose[2].translation[1] = std::nan("");
  EXPECT_EQ(testing::error_of([&] { write_tables(t, dir_.str(), "out"); }),
            (dir_.path() / "out" / "ego_pose.json").string() + ": token " + tok(t.ego_pose[2].token) +
                ": field \"translation\": not a finite number, which JSON cannot hold");
  EXPECT_FALSE(std::filesystem::exists(dir_.path() / "out" / "ego_pose.json"));
}

}  // namespace
}  // namespace sot::nuscenes

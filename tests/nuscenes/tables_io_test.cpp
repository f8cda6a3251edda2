// The table reader and writer: lossless round trips, the devkit layout, chunking and threads.
#include <gtest/gtest.h>

#include "datasets/nuscenes/json_token.hpp"
#include "src/core/error.hpp"
#include "tests/nuscenes/tables_fixture.hpp"

namespace sot::nuscenes {
namespace {

using testing::ScratchDir;

TEST(TablesRoundTrip, RandomTablesSurviveWriteThenLoad) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Tables original = testing::make_tables(seed);
    resolve_links(original);
    ScratchDir dir("roundtrip");
    write_tables(original, dir.str(), "v1.0-custom");
    const Tables loaded = load_tables(dir.str(), "v1.0-custom");
    testing::expect_same_tables(original, loaded);
    // Spot checks that the generator covers what matters.
    ASSERT_TRUE(loaded.calibrated_sensor[1].camera_intrinsic.has_value());
    EXPECT_FALSE(loaded.calibrated_sensor[0].camera_intrinsic.has_value());
    EXPECT_EQ(loaded.sample.front().prev_index, kNone);
    EXPECT_EQ(loaded.sample[1].prev_index, 0);
    EXPECT_EQ(loaded.sample_data[0].ego_pose_index, 0);
  }
}

TEST(TablesRoundTrip, WritingTheLoadedTablesAgainGivesTheSameBytes) {
  Tables original = testing::make_tables(7);
  resolve_links(original);
  ScratchDir dir("rewrite");
  write_tables(original, dir.str(), "a");
  write_tables(load_tables(dir.str(), "a"), dir.str(), "b");
  for (const char* table : {"log", "scene", "sample", "sensor", "calibrated_sensor", "ego_pose", "sample_data",
                            "category", "attribute", "visibility", "instance", "sample_annotation"}) {
    const std::string name = std::string(table) + ".json";
    EXPECT_EQ(testing::read_text(dir.path() / "a" / name), testing::read_text(dir.path() / "b" / name)) << name;
  }
}

TEST(TablesFormat, WriterUsesTheDevkitLayout) {
  Tables t;
  Sensor lidar{make_token("s", 1), "LIDAR_TOP", "lidar"};
  Sensor cam{make_token("s", 2), "CAM_FRONT", "camera"};
  t.sensor = {lidar, cam};
  CalibratedSensor c;
  c.token = make_token("c", 1);
  c.sensor_token = cam.token;
  c.translation = {1.70079118954, 0.0159456324149, 1.51095763913};
  c.rotation = {0.4998015430569128, -0.5030316162024876, 0.4997798114386805, -0.49737083824542755};
  Eigen::Matrix3d k;
  k << 1266.417203046554, 0.0, 816.2670197447984, 0.0, 1266.417203046554, 491.50706579294757, 0.0, 0.0, 1.0;
  c.camera_intrinsic = k;
  CalibratedSensor l;
  l.token = make_token("c", 2);
  l.sensor_token = lidar.token;
  l.translation = {0.985793, 0.0, 1.84019};
  l.rotation = {0.706749235646644, -0.015300993788500868, 0.01739745181256607, -0.7070846669051719};
  t.calibrated_sensor = {c, l};
  ScratchDir dir("format");
  write_tables(t, dir.str(), "v");
  const std::string expected = "[\n{\n\"token\": \"" + c.token.str() + "\",\n\"sensor_token\": \"" + cam.token.str() +
                               "\",\n\"translation\": [\n1.70079118954,\n0.0159456324149,\n1.51095763913\n],\n"
                               "\"rotation\": [\n0.4998015430569128,\n-0.5030316162024876,\n0.4997798114386805,\n"
                               "-0.49737083824542755\n],\n\"camera_intrinsic\": [\n[\n1266.417203046554,\n0.0,\n"
                               "816.2670197447984\n],\n[\n0.0,\n1266.417203046554,\n491.50706579294757\n],\n[\n0.0,\n"
                               "0.0,\n1.0\n]\n]\n},\n{\n\"token\": \"" +
                               l.token.str() + "\",\n\"sensor_token\": \"" + lidar.token.str() +
                               "\",\n\"translation\": [\n0.985793,\n0.0,\n1.84019\n],\n\"rotation\": [\n"
                               "0.706749235646644,\n-0.015300993788500868,\n0.01739745181256607,\n"
                               "-0.7070846669051719\n],\n\"camera_intrinsic\": []\n}\n]";
  EXPECT_EQ(testing::read_text(dir.path() / "v" / "calibrated_sensor.json"), expected);
  EXPECT_EQ(testing::read_text(dir.path() / "v" / "log.json"), "[]");
}

TEST(TablesFormat, ReaderAcceptsAnyFieldOrderCompactLayoutAndUnknownFields) {
  Tables t = testing::make_tables(11);
  resolve_links(t);
  ScratchDir dir("order");
  write_tables(t, dir.str(), "v");
  const Log& log = t.log[0];
  std::string upper = t.log[1].token.str();  // tokens are read in either case
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  testing::write_text(dir.path() / "v" / "log.json",
                      "  [{\"location\":\"boston-seaport \\\"quoted\\\" \\\\ back\\\\slash \\n new line \\t \\u00fc\","
                      "\"extra\":{\"a\":[1,2.5e3,{\"b\":null}],\"c\":true},\"vehicle\":\"n015\",\"token\":\"" +
                          log.token.str() + "\",\"date_captured\":\"2018-07-24\",\"logfile\":\"" + log.logfile +
                          "\"} ,\r\n\t{\"token\":\"" + upper +
                          "\",\"logfile\":\"\",\"vehicle\":\"\",\"date_captured\":\"\",\"location\":\"\"}]\n\n");
  t.log[1].logfile = t.log[1].vehicle = t.log[1].date_captured = t.log[1].location = "";
  const Tables loaded = load_tables(dir.str(), "v");
  testing::expect_same_tables(t, loaded);
}

TEST(TablesLoad, OptionalTablesMayBeAbsent) {
  Tables t = testing::make_tables(5);
  for (auto& a : t.sample_annotation) {  // without the tables, annotations can name none
    a.attribute_tokens.clear();
    a.visibility_token.clear();
  }
  resolve_links(t);
  ScratchDir dir("optional");
  write_tables(t, dir.str(), "v");
  std::filesystem::remove(dir.path() / "v" / "attribute.json");
  std::filesystem::remove(dir.path() / "v" / "visibility.json");
  const Tables loaded = load_tables(dir.str(), "v");
  EXPECT_TRUE(loaded.attribute.empty());
  EXPECT_TRUE(loaded.visibility.empty());
  t.attribute.clear();
  t.visibility.clear();
  testing::expect_same_tables(t, loaded);
}

TEST(TablesLoad, SameResultForAnyChunkSizeAndThreadCount) {
  Tables t = testing::make_tables(9, {3, 4, 5, 3, 4});
  resolve_links(t);
  ScratchDir dir("chunks");
  write_tables(t, dir.str(), "v");
  for (std::size_t chunk : {std::size_t{1}, std::size_t{7}, std::size_t{300}, std::size_t{4096}, std::size_t{1} << 22}) {
    for (int threads : {1, 2}) {
      SCOPED_TRACE("chunk " + std::to_string(chunk) + ", threads " + std::to_string(threads));
      LoadOptions options;
      options.threads = threads;
      options.chunk_bytes = chunk;
      testing::expect_same_tables(t, load_tables(dir.str(), "v", options));
    }
  }
}

TEST(TablesLinks, ResolveLinksWorksInMemory) {
  Tables t = testing::make_tables(4);
  resolve_links(t);
  for (std::size_t i = 0; i < t.sample_data.size(); ++i) {
    const SampleData& d = t.sample_data[i];
    ASSERT_EQ(t.sample[static_cast<std::size_t>(d.sample_index)].token, d.sample_token);
    ASSERT_EQ(t.ego_pose[static_cast<std::size_t>(d.ego_pose_index)].token, d.ego_pose_token);
    ASSERT_EQ(t.calibrated_sensor[static_cast<std::size_t>(d.calibrated_sensor_index)].token, d.calibrated_sensor_token);
    if (d.prev.is_null()) {
      ASSERT_EQ(d.prev_index, kNone);
    } else {
      ASSERT_EQ(t.sample_data[static_cast<std::size_t>(d.prev_index)].token, d.prev);
    }
    if (d.next.is_null()) {
      ASSERT_EQ(d.next_index, kNone);
    } else {
      ASSERT_EQ(t.sample_data[static_cast<std::size_t>(d.next_index)].token, d.next);
    }
  }
  for (const Instance& inst : t.instance) {
    EXPECT_EQ(t.sample_annotation[static_cast<std::size_t>(inst.first_annotation_index)].token,
              inst.first_annotation_token);
    EXPECT_EQ(t.category[static_cast<std::size_t>(inst.category_index)].token, inst.category_token);
  }
  Tables broken = t;
  broken.sample_data[3].ego_pose_token = make_token("nowhere", 1);
  EXPECT_EQ(testing::error_of([&] { resolve_links(broken); }),
            "sample_data.json: token " + t.sample_data[3].token.str() +
                ": field \"ego_pose_token\": dangling link to ego_pose \"" + make_token("nowhere", 1).str() + "\"");
  broken = t;
  broken.scene[1].log_token = Token::null();
  EXPECT_EQ(testing::error_of([&] { resolve_links(broken, "/d/v"); }),
            "/d/v/scene.json: token " + t.scene[1].token.str() + ": field \"log_token\": empty link to log");
}

TEST(TablesToken, FastParserAgreesWithTokenParse) {
  std::mt19937_64 rng(42);
  const std::string alphabet = "0123456789abcdefABCDEFgG/:@`{ \x7f\x80\xff";
  for (int trial = 0; trial < 200000; ++trial) {
    std::string s;
    const std::size_t length = trial % 10 == 0 ? rng() % 40 : 32;
    for (std::size_t i = 0; i < length; ++i) {
      // Mostly hex digits, sometimes one of the characters next to their ranges.
      s += rng() % 16 == 0 ? alphabet[rng() % alphabet.size()] : alphabet[rng() % 22];
    }
    if (trial % 1000 == 0) s = std::string(32, '0');
    const auto expected = Token::parse(s);
    const auto got = json::parse_token(s);
    ASSERT_EQ(expected.has_value(), got.has_value()) << s;
    if (expected) {
      ASSERT_EQ(*expected, *got) << s;
      char text[32];
      if (!got->is_null()) {
        json::format_token(*got, text);
        ASSERT_EQ(std::string(text, 32), got->str());
      }
    }
  }
}

}  // namespace
}  // namespace sot::nuscenes

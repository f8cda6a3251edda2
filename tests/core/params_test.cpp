// The one JSON parameter reader: parse errors with positions, typed access, schemas with
// defaults, unknown keys with suggestions, bounds, and defaults printed that read back.
#include <gtest/gtest.h>

#include "src/core/error.hpp"
#include "src/core/params.hpp"
#include "tests/support/input_error.hpp"

namespace sot::params {
namespace {

using nlohmann::json;

std::string error_of(const std::function<void()>& f) { return sot::testing::input_error_of(f); }

struct Lens {
  double focal_mm = 35.0;
  std::vector<double> distortion = {0.0, 0.0};
  bool operator==(const Lens&) const = default;
};

struct Camera {
  std::string name = "front";
  int width = 1600;
  long long exposure_us = 1000;
  std::uint64_t seed = 7;
  float gain = 1.5f;
  bool colour = true;
  std::string mode = "day";
  std::vector<std::string> labels = {"car"};
  std::array<double, 3> offset{0.0, 0.0, 1.5};
  Lens lens;
  bool operator==(const Camera&) const = default;
};

const Schema<Lens>& lens_schema() {
  static const Schema<Lens> s = Schema<Lens>()
                                    .field("focal_mm", &Lens::focal_mm, "mm", "focal length", Range::above(0))
                                    .field("distortion", &Lens::distortion, "", "radial terms k1, k2", Check::count(2, Range::between(-1, 1)));
  return s;
}

const Schema<Camera>& camera_schema() {
  static const Schema<Camera> s =
      Schema<Camera>()
          .required("name", &Camera::name, "", "camera name", Check::non_empty())
          .field("width", &Camera::width, "px", "image width", Range::between(1, 10000))
          .field("exposure_us", &Camera::exposure_us, "us", "exposure time", Range::at_least(0))
          .field("seed", &Camera::seed, "", "noise seed")
          .field("gain", &Camera::gain, "", "sensor gain", Range::between(0, 10))
          .field("colour", &Camera::colour, "", "colour sensor")
          .field("mode", &Camera::mode, "", "exposure mode", Check::one_of({"day", "night"}))
          .field("labels", &Camera::labels, "", "classes it sees", Check::one_of({"car", "truck", "pedestrian"}))
          .field("offset", &Camera::offset, "m", "mount offset x, y, z")
          .block("lens", &Camera::lens, lens_schema())
          .rule([](const Camera& c, const Value& v) {
            if (c.mode == "night" && c.exposure_us < 100) v.fail_at("exposure_us", "must be >= 100 in night mode");
          });
  return s;
}

Camera read_camera(const std::string& text) { return camera_schema().read(parse(text, "cam.json"), "cam.json"); }

TEST(ParamsParse, ErrorsGiveLineAndColumn) {
  EXPECT_EQ(error_of([] { parse("{\n  \"a\": 1,\n  \"b\": }", "p.json"); }),
            "p.json: line 3, column 8: malformed JSON: syntax error while parsing value - unexpected '}'; expected '[', '{', or a literal");
  EXPECT_EQ(error_of([] { parse("", "p.json"); }).rfind("p.json: line 1, column 0: malformed JSON: ", 0), 0u);
  EXPECT_EQ(error_of([] { parse("[1, 2] x", "p.json"); }).rfind("p.json: line 1, column 8: malformed JSON: ", 0), 0u);
}

TEST(ParamsParse, PositionAgreesWithNlohmann) {
  const std::string text = "{\"a\": [1,\n 2,\n  tru]}";
  std::string theirs;
  try {
    const json parsed = json::parse(text);
    ADD_FAILURE() << "parsed " << parsed.dump();
  } catch (const json::parse_error& e) {
    theirs = e.what();
  }
  const std::string ours = error_of([&] { parse(text, "f"); });
  const std::string where = ours.substr(3, ours.find(": ", 3) - 3);  // "line L, column C"
  EXPECT_NE(theirs.find(where), std::string::npos) << theirs << " vs " << ours;
}

TEST(ParamsParse, NumberOverflowIsAnInputErrorWithPosition) {
  EXPECT_EQ(error_of([] { parse("{\"score\": 1e999}", "m.json"); }), "m.json: line 1, column 15: number 1e999 is outside the range of a double");
  EXPECT_EQ(error_of([] { parse("[0,\n-1e400]", "m.json"); }), "m.json: line 2, column 6: number -1e400 is outside the range of a double");
  EXPECT_EQ(parse("1e308", "m.json").get<double>(), 1e308);
}

TEST(ParamsParse, KeyGivenTwiceIsRejected) {
  EXPECT_EQ(error_of([] { parse("{\"a\": {\"b\": 1, \"b\": 2}}", "d.json"); }), "d.json: a.b: key given twice");
  EXPECT_EQ(error_of([] { parse("[{\"x\": 1}, {\"x\": 1, \"x\": 1}]", "d.json"); }), "d.json: [1].x: key given twice");
}

TEST(ParamsParse, BuildsTheSameDomAsNlohmann) {
  const std::string text = R"({"a": [1, -2, 3.5, "s", null, true, {"b": []}], "c": {}, "d": 18446744073709551615})";
  EXPECT_EQ(parse(text, "f"), json::parse(text));
}

TEST(ParamsSchema, MissingKeysKeepDefaults) {
  const Camera c = read_camera(R"({"name": "front", "width": 800, "lens": {"focal_mm": 50}})");
  Camera want;
  want.width = 800;
  want.lens.focal_mm = 50;
  EXPECT_EQ(c, want);
}

TEST(ParamsSchema, UnknownKeyIsNamedWithTheNearestKnownKey) {
  EXPECT_EQ(error_of([] { read_camera(R"({"name": "f", "widht": 800})"); }), "cam.json: widht: unknown key 'widht' (did you mean 'width'?)");
  EXPECT_EQ(error_of([] { read_camera(R"({"name": "f", "lens": {"focal_m": 5}})"); }),
            "cam.json: lens.focal_m: unknown key 'focal_m' (did you mean 'focal_mm'?)");
  EXPECT_EQ(error_of([] { read_camera(R"({"name": "f", "zzzzzzzz": 1})"); }), "cam.json: zzzzzzzz: unknown key 'zzzzzzzz'");
  // Notes for readers are allowed, as strings.
  EXPECT_EQ(read_camera(R"({"about": "a note", "name": "f"})").name, "f");
  EXPECT_EQ(error_of([] { read_camera(R"({"about": 3, "name": "f"})"); }), "cam.json: about: wrong type: expected a string (a note for readers)");
}

TEST(ParamsSchema, WrongTypesAreNamed) {
  EXPECT_EQ(error_of([] { read_camera(R"({"name": "f", "width": "wide"})"); }), "cam.json: width: wrong type: expected an integer, got a string");
  EXPECT_EQ(error_of([] { read_camera(R"({"name": "f", "width": 2.5})"); }), "cam.json: width: wrong type: expected an integer, got the number 2.5");
  EXPECT_EQ(error_of([] { read_camera(R"({"name": "f", "colour": 1})"); }), "cam.json: colour: wrong type: expected true or false, got the integer 1");
  EXPECT_EQ(error_of([] { read_camera(R"({"name": "f", "lens": {"focal_mm": null}})"); }), "cam.json: lens.focal_mm: wrong type: expected a number, got null");
  EXPECT_EQ(error_of([] { read_camera(R"({"name": "f", "lens": 3})"); }), "cam.json: lens: wrong type: expected an object, got the integer 3");
  EXPECT_EQ(error_of([] { read_camera(R"({"name": "f", "labels": "car"})"); }), "cam.json: labels: wrong type: expected an array, got a string");
  EXPECT_EQ(error_of([] { read_camera(R"({"name": "f", "offset": [1, 2, "z"]})"); }), "cam.json: offset[2]: wrong type: expected a number, got a string");
  EXPECT_EQ(error_of([] { camera_schema().read(json::array(), "cam.json"); }), "cam.json: wrong type: expected an object, got an array");
}

TEST(ParamsSchema, BoundsAndChoicesAreChecked) {
  EXPECT_EQ(error_of([] { read_camera(R"({"name": "f", "width": 0})"); }), "cam.json: width: 0 is out of range (must be 1..10000)");
  EXPECT_EQ(error_of([] { read_camera(R"({"name": "f", "lens": {"focal_mm": 0}})"); }), "cam.json: lens.focal_mm: 0 is out of range (must be > 0)");
  EXPECT_EQ(error_of([] { read_camera(R"({"name": "f", "exposure_us": -5})"); }), "cam.json: exposure_us: -5 is out of range (must be >= 0)");
  EXPECT_EQ(error_of([] { read_camera(R"({"name": "f", "gain": 10.5})"); }), "cam.json: gain: 10.5 is out of range (must be 0..10)");
  EXPECT_EQ(error_of([] { read_camera(R"({"name": "f", "mode": "dusk"})"); }), "cam.json: mode: \"dusk\" is not one of: day, night");
  EXPECT_EQ(error_of([] { read_camera(R"({"name": "f", "labels": ["car", "tree"]})"); }),
            "cam.json: labels[1]: \"tree\" is not one of: car, truck, pedestrian");
  EXPECT_EQ(error_of([] { read_camera(R"({"name": "f", "lens": {"distortion": [0.1]}})"); }), "cam.json: lens.distortion: has 1 elements, expected 2");
  EXPECT_EQ(error_of([] { read_camera(R"({"name": "f", "lens": {"distortion": [0.1, 2]}})"); }),
            "cam.json: lens.distortion[1]: 2 is out of range (must be -1..1)");
  EXPECT_EQ(error_of([] { read_camera(R"({"name": "f", "offset": [1, 2]})"); }), "cam.json: offset: has 2 elements, expected 3");
  EXPECT_EQ(error_of([] { read_camera(R"({"name": ""})"); }), "cam.json: name: must not be empty");
  EXPECT_EQ(error_of([] { read_camera(R"({"width": 3})"); }), "cam.json: missing field \"name\"");
  EXPECT_EQ(error_of([] { read_camera(R"({"name": "f", "mode": "night", "exposure_us": 10})"); }), "cam.json: exposure_us: must be >= 100 in night mode");
}

TEST(ParamsSchema, IntegersOutsideTheirTypeAreRejected) {
  EXPECT_EQ(error_of([] { read_camera(R"({"name": "f", "seed": -1})"); }), "cam.json: seed: -1 is out of range (must be >= 0)");
  EXPECT_EQ(read_camera(R"({"name": "f", "seed": 18446744073709551615})").seed, 18446744073709551615ULL);
  EXPECT_EQ(error_of([] { read_camera(R"({"name": "f", "exposure_us": 9223372036854775808})"); }),
            "cam.json: exposure_us: 9223372036854775808 is out of range (larger than a 64-bit signed integer)");
  EXPECT_EQ(error_of([] { read_camera(R"({"name": "f", "gain": 1e300})"); }), "cam.json: gain: 1e+300 is outside the range of its type");
  // A JSON built in code can hold what the parser refuses.
  EXPECT_EQ(error_of([] { camera_schema().read(json{{"name", "f"}, {"lens", {{"focal_mm", INFINITY}}}}, "c"); }),
            "c: lens.focal_mm: is not a finite number");
}

TEST(ParamsSchema, DefaultsPrintedReadBackToTheSameStruct) {
  const json printed = camera_schema().to_json(Camera{});
  EXPECT_EQ(camera_schema().read(parse(printed.dump(1), "printed"), "printed"), Camera{});
  Camera other;
  other.name = "back";
  other.seed = 18446744073709551615ULL;
  other.gain = 0.1f;
  other.lens.focal_mm = 0.1 + 0.2;  // not short in decimal
  other.labels = {};
  EXPECT_EQ(camera_schema().read(parse(camera_schema().to_json(other).dump(), "p"), "p"), other);
}

TEST(ParamsSchema, DescribeGivesDefaultUnitAndAllowedValues) {
  const nlohmann::ordered_json d = camera_schema().describe();
  EXPECT_EQ(d.at("width"), (nlohmann::ordered_json{
                               {"default", 1600}, {"type", "integer"}, {"unit", "px"}, {"allowed", "1..10000"}, {"about", "image width"}}));
  EXPECT_EQ(d.begin().key(), "name");  // declaration order
  EXPECT_EQ(d.at("name").at("allowed"), "not empty");
  EXPECT_EQ(d.at("lens").at("focal_mm").at("allowed"), "> 0");
  EXPECT_EQ(d.at("lens").at("distortion").at("allowed"), "size 2; -1..1");
  EXPECT_EQ(d.at("lens").at("distortion").at("type"), "list of number");
  EXPECT_EQ(d.at("name").at("required"), true);
  EXPECT_EQ(d.at("mode").at("allowed"), "one of: day, night");
}

TEST(ParamsValue, TypedAccessForDataFiles) {
  const json j = parse(R"({"box": [0, 1, 2, 3], "items": [{"score": 0.5}, {"score": 2}]})", "d.json");
  const Value root(j, "d.json");
  EXPECT_EQ((root.get<std::array<float, 4>>("box")), (std::array<float, 4>{0, 1, 2, 3}));
  EXPECT_EQ(root.at("items").size(), 2u);
  EXPECT_EQ(root.at("items").at(0).get<double>("score", Range::between(0, 1)), 0.5);
  EXPECT_EQ(error_of([&] { root.at("items").at(1).get<double>("score", Range::between(0, 1)); }),
            "d.json: items[1].score: 2 is out of range (must be 0..1)");
  EXPECT_EQ(error_of([&] { root.at("items").at(2); }), "d.json: items: has no element 2");
  EXPECT_EQ(error_of([&] { root.get<int>("count"); }), "d.json: missing field \"count\"");
  EXPECT_EQ(error_of([&] { root.at("items").at(0).allow_only({"scores"}); }),
            "d.json: items[0].score: unknown key 'score' (did you mean 'scores'?)");
}

TEST(ParamsNearestKey, SuggestsOnlyCloseKeys) {
  EXPECT_EQ(nearest_key("lane_widht_m", {"lane_width_m", "max_lanes_per_direction"}), "lane_width_m");
  EXPECT_EQ(nearest_key("colour", {"lane_width_m", "rings"}), "");
  EXPECT_EQ(nearest_key("ring", {"rings", "rang"}), "rings");  // first of equally near keys
  EXPECT_EQ(nearest_key("Van", {"Car", "Bus"}), "");            // two edits in three letters: no guess
  EXPECT_EQ(nearest_key("widht", {"width"}), "width");          // a swap is one edit
}

}  // namespace
}  // namespace sot::params

// Mask file round trip and every kind of bad input, with the exact error messages.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "src/core/error.hpp"
#include "src/masks/mask_file.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/input_error.hpp"

namespace sot::masks {
namespace {

// One scratch folder for the test program, removed at exit.
std::string temp_dir() {
  static const sot::testing::ScratchDir dir("masks-test");
  return dir.str();
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

MaskFile sample() {
  MaskFile mf;
  mf.sample_data_token = "0123456789abcdef0123456789abcdef";
  mf.width = 6;
  mf.height = 4;
  cv::Mat1b a(4, 6, std::uint8_t{0}), b(4, 6, std::uint8_t{0});
  a(cv::Rect(1, 1, 2, 2)) = 1;
  b(cv::Rect(3, 0, 3, 4)) = 1;
  mf.instances.push_back({"car", 0.9f, {1, 1, 3, 3}, encode(a), ""});
  mf.instances.push_back({"pedestrian", 0.25f, {3, 0, 6, 4}, encode(b), ""});
  return mf;
}

std::string error_of(const std::string& path) {
  return sot::testing::input_error_of([&] { read_mask_file(path); });
}

TEST(MaskFile, PathForImage) {
  EXPECT_EQ(mask_path_for("samples/CAM_FRONT/n015__CAM_FRONT__1532402927612460.jpg"),
            "masks/CAM_FRONT/n015__CAM_FRONT__1532402927612460.json");
  EXPECT_EQ(mask_path_for("sweeps/CAM_BACK/a.b.jpg"), "masks/CAM_BACK/a.b.json");
}

TEST(MaskFile, RoundTrip) {
  const std::string path = temp_dir() + "/round.json";
  const MaskFile mf = sample();
  write_mask_file(path, mf);
  const MaskFile back = read_mask_file(path);
  EXPECT_EQ(back.sample_data_token, mf.sample_data_token);
  EXPECT_EQ(back.width, 6);
  EXPECT_EQ(back.height, 4);
  ASSERT_EQ(back.instances.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.instances[i].label, mf.instances[i].label);
    EXPECT_FLOAT_EQ(back.instances[i].score, mf.instances[i].score);
    EXPECT_EQ(back.instances[i].box_xyxy, mf.instances[i].box_xyxy);
    EXPECT_EQ(back.instances[i].rle.counts, mf.instances[i].rle.counts);
  }
}

TEST(MaskFile, ExactLayout) {
  // The car mask: columns 1 and 2, rows 1..2 of a 4x6 image -> runs 5,2,2,2,13 -> "5220;"
  // (the fifth count is coded as 13 - 2 = 11 = ';').
  MaskFile mf = sample();
  mf.instances.resize(1);
  const std::string path = temp_dir() + "/layout.json";
  write_mask_file(path, mf);
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text,
            "{\"format\":\"sotbench-masks-1\",\"height\":4,\"instances\":[{\"box_xyxy\":[1.0,1.0,3.0,3.0],\"label\":\"car\","
            "\"rle\":{\"counts\":\"5220;\",\"size\":[4,6]},\"score\":0.9}],\"sample_data_token\":"
            "\"0123456789abcdef0123456789abcdef\",\"width\":6}\n");
}

// The optional annotation token: written only when known, read back, absent stays "".
TEST(MaskFile, AnnotationTokenIsOptionalAndRoundTrips) {
  MaskFile mf = sample();
  mf.instances[0].annotation = "00112233445566778899aabbccddeeff";
  const std::string path = temp_dir() + "/annotation.json";
  write_mask_file(path, mf);
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"annotation\":\"00112233445566778899aabbccddeeff\""), std::string::npos) << text;
  EXPECT_EQ(text.find("annotation"), text.rfind("annotation")) << "only the instance that has one writes the field";
  const MaskFile back = read_mask_file(path);
  ASSERT_EQ(back.instances.size(), 2u);
  std::size_t with = 0;
  for (const auto& inst : back.instances) {
    if (inst.label == mf.instances[0].label) {
      EXPECT_EQ(inst.annotation, mf.instances[0].annotation);
      ++with;
    } else {
      EXPECT_EQ(inst.annotation, "");
    }
  }
  EXPECT_EQ(with, 1u);
}

TEST(MaskFile, ReadSortsByDecreasingScore) {
  const std::string path = temp_dir() + "/order.json";
  MaskFile mf = sample();
  std::swap(mf.instances[0], mf.instances[1]);
  write_mask_file(path, mf);
  const MaskFile back = read_mask_file(path);
  EXPECT_EQ(back.instances[0].label, "car");
  EXPECT_EQ(back.instances[1].label, "pedestrian");
}

struct BadCase {
  const char* name;
  const char* body;
  const char* message;  // the part after "<file>: "
};

class MaskFileBad : public ::testing::TestWithParam<BadCase> {};

TEST_P(MaskFileBad, NamesFileInstanceAndProblem) {
  const BadCase& c = GetParam();
  const std::string path = temp_dir() + "/" + c.name + ".json";
  write_text(path, c.body);
  if (c.message == nullptr) {  // the parser's own wording follows the position
    EXPECT_EQ(error_of(path).rfind(path + ": line 1, column ", 0), 0u) << error_of(path);
    EXPECT_NE(error_of(path).find(": malformed JSON: "), std::string::npos) << error_of(path);
  } else {
    EXPECT_EQ(error_of(path), path + ": " + c.message);
  }
}

#define HEAD "{\"format\":\"sotbench-masks-1\",\"sample_data_token\":\"t\",\"width\":6,\"height\":4,\"instances\":["
const BadCase kBad[] = {
    {"malformed", HEAD "{\"label\":", nullptr},
    {"missing_counts", HEAD "{\"label\":\"car\",\"score\":0.5,\"box_xyxy\":[0,0,1,1],\"rle\":{\"size\":[4,6]}}]}",
     "instances[0].rle: missing field \"counts\""},
    {"missing_label", HEAD "{\"score\":0.5,\"box_xyxy\":[0,0,1,1],\"rle\":{\"size\":[4,6],\"counts\":\"O\"}}]}",
     "instances[0]: missing field \"label\""},
    {"missing_width", "{\"format\":\"sotbench-masks-1\",\"sample_data_token\":\"t\",\"height\":4,\"instances\":[]}",
     "missing field \"width\""},
    {"size_mismatch",
     HEAD "{\"label\":\"car\",\"score\":0.5,\"box_xyxy\":[0,0,1,1],\"rle\":{\"size\":[4,6],\"counts\":\"h0\"}},"
          "{\"label\":\"car\",\"score\":0.4,\"box_xyxy\":[0,0,1,1],\"rle\":{\"size\":[2,3],\"counts\":\"6\"}}]}",
     "instances[1].rle.size: rle size 2x3 (height x width) differs from the image size 4x6"},
    {"counts_short",
     HEAD "{\"label\":\"car\",\"score\":0.5,\"box_xyxy\":[0,0,1,1],\"rle\":{\"size\":[4,6],\"counts\":\"52\"}}]}",
     "instances[0].rle.counts: rle counts do not decode: runs add up to 7 pixels, not 4x6 = 24"},
    {"counts_bad_char",
     HEAD "{\"label\":\"car\",\"score\":0.5,\"box_xyxy\":[0,0,1,1],\"rle\":{\"size\":[4,6],\"counts\":\"5 2\"}}]}",
     "instances[0].rle.counts: rle counts do not decode: character 1 (' ') is outside the code range '0'..'o'"},
    {"counts_unterminated",
     HEAD "{\"label\":\"car\",\"score\":0.5,\"box_xyxy\":[0,0,1,1],\"rle\":{\"size\":[4,6],\"counts\":\"5X\"}}]}",
     "instances[0].rle.counts: rle counts do not decode: string ends inside a count (character 2)"},
    {"score_range", HEAD "{\"label\":\"car\",\"score\":1.5,\"box_xyxy\":[0,0,1,1],\"rle\":{\"size\":[4,6],\"counts\":\"h0\"}}]}",
     "instances[0].score: 1.5 is out of range (must be 0..1)"},
    {"box_short", HEAD "{\"label\":\"car\",\"score\":0.5,\"box_xyxy\":[0,0,1],\"rle\":{\"size\":[4,6],\"counts\":\"h0\"}}]}",
     "instances[0].box_xyxy: has 3 elements, expected 4"},
    // A number beyond the double range is an InputError with its position.
    {"score_overflow", HEAD "{\"label\":\"car\",\"score\":1e999,\"box_xyxy\":[0,0,1,1],\"rle\":{\"size\":[4,6],\"counts\":\"h0\"}}]}",
     "line 1, column 115: number 1e999 is outside the range of a double"},
    {"score_type", HEAD "{\"label\":\"car\",\"score\":\"high\",\"box_xyxy\":[0,0,1,1],\"rle\":{\"size\":[4,6],\"counts\":\"h0\"}}]}",
     "instances[0].score: wrong type: expected a number, got a string"},
    {"box_huge", HEAD "{\"label\":\"car\",\"score\":0.5,\"box_xyxy\":[0,0,1,1e300],\"rle\":{\"size\":[4,6],\"counts\":\"h0\"}}]}",
     "instances[0].box_xyxy[3]: 1e+300 is outside the range of its type"},
    {"unknown_key", HEAD "{\"label\":\"car\",\"scor\":0.5,\"box_xyxy\":[0,0,1,1],\"rle\":{\"size\":[4,6],\"counts\":\"h0\"}}]}",
     "instances[0].scor: unknown key 'scor' (did you mean 'score'?)"},
    {"annotation_not_token",
     HEAD "{\"label\":\"car\",\"score\":0.5,\"box_xyxy\":[0,0,1,1],\"rle\":{\"size\":[4,6],\"counts\":\"h0\"},\"annotation\":\"car-1\"}]}",
     "instances[0].annotation: not a sample_annotation token (32 hex digits): \"car-1\""},
    {"annotation_type",
     HEAD "{\"label\":\"car\",\"score\":0.5,\"box_xyxy\":[0,0,1,1],\"rle\":{\"size\":[4,6],\"counts\":\"h0\"},\"annotation\":7}]}",
     "instances[0].annotation: wrong type: expected a string, got the integer 7"},
    {"negative_width", "{\"format\":\"sotbench-masks-1\",\"sample_data_token\":\"t\",\"width\":-6,\"height\":4,\"instances\":[]}",
     "width: -6 is out of range (must be 0..1000000)"},
    {"format", "{\"format\":\"other\",\"sample_data_token\":\"t\",\"width\":6,\"height\":4,\"instances\":[]}",
     "format: unknown format \"other\" (expected \"sotbench-masks-1\")"},
};
#undef HEAD

INSTANTIATE_TEST_SUITE_P(All, MaskFileBad, ::testing::ValuesIn(kBad),
                         [](const ::testing::TestParamInfo<BadCase>& param_info) { return std::string(param_info.param.name); });

}  // namespace
}  // namespace sot::masks

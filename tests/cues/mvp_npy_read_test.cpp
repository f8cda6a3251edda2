// The MVCTrack export read back by the project's own reader: the bytes cues::mvp_npy_bytes writes
// (src/cues/mvp_export.hpp) parse with npy::parse_npy_dict (src/core/npy_dict.hpp) into the same
// float32 values, bit for bit, the same one-hot, scores and scan indices.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "src/core/npy_dict.hpp"
#include "src/cues/mvp_export.hpp"

namespace {

using namespace sot;

std::uint32_t bits(double value_read) { return std::bit_cast<std::uint32_t>(static_cast<float>(value_read)); }
std::uint32_t bits(float written) { return std::bit_cast<std::uint32_t>(written); }

TEST(MvpNpyRead, TheExportReadsBackBitIdentical) {
  const std::vector<std::string> classes = {"car", "truck", "bus", "trailer", "construction_vehicle",
                                            "pedestrian", "motorcycle", "bicycle", "traffic_cone", "barrier"};
  contracts::Frame frame;
  const int n = 50;
  frame.sensor_points.xyz.resize(3, n);
  for (int i = 0; i < n; ++i) {
    // Values with every float32 mantissa bit in play (thirds, square roots), negative ones too.
    frame.sensor_points.xyz.col(i) << std::sqrt(2.0 + i) * 10.0, -i / 3.0, 1.0 / (i + 7.0);
    frame.sensor_points.intensity.push_back(static_cast<float>(i) * 2.5f);
  }
  cues::CueSet set;
  set.masks = {{0, 0, "pedestrian", 0.8125f, 3, 10.0, 0, ""}, {1, 2, "barrier", 0.3f, 2, 20.0, 0, ""},
               {2, 1, "not-a-class", 0.55f, 1, 5.0, 0, ""}};
  for (int i = 0; i < 7; ++i) {
    cues::Cue c;
    c.lidar_xyz << 1.0 / (3.0 + i), -std::exp(i * 0.7), 1e-3 * std::sqrt(5.0 + i);
    c.camera = set.masks[static_cast<std::size_t>(i % 3)].camera;
    c.mask = set.masks[static_cast<std::size_t>(i % 3)].mask;
    set.cues.push_back(c);
  }
  for (const int scan : {3, 17, 49, 0}) set.foreground.push_back({scan, set.masks[static_cast<std::size_t>(scan % 3)].camera,
                                                                   set.masks[static_cast<std::size_t>(scan % 3)].mask});

  const std::string bytes = cues::mvp_npy_bytes(frame, set, classes);
  const npy::Dict d = npy::parse_npy_dict(bytes, "export.npy");
  ASSERT_EQ(d.arrays.size(), 3u);
  EXPECT_TRUE(d.other_keys.empty());
  const npy::Array& v = d.arrays.at("virtual_points");
  const npy::Array& r = d.arrays.at("real_points");
  const npy::Array& idx = d.arrays.at("real_points_indice");
  ASSERT_EQ(v.shape, (std::vector<std::int64_t>{7, 14}));
  ASSERT_EQ(r.shape, (std::vector<std::int64_t>{4, 15}));
  ASSERT_EQ(idx.shape, (std::vector<std::int64_t>{4}));
  EXPECT_EQ(v.kind, 'f');
  EXPECT_EQ(v.item_bytes, 4);
  EXPECT_EQ(idx.kind, 'i');
  EXPECT_EQ(idx.item_bytes, 8);

  const auto one_hot = [&](int m) {  // the 10 class columns and the score of mask m, as written
    std::vector<float> row(classes.size(), 0.0f);
    for (std::size_t k = 0; k < classes.size(); ++k) row[k] = classes[k] == set.masks[static_cast<std::size_t>(m)].label ? 1.0f : 0.0f;
    row.push_back(set.masks[static_cast<std::size_t>(m)].score);
    return row;
  };
  for (std::size_t i = 0; i < set.cues.size(); ++i) {
    SCOPED_TRACE("virtual point " + std::to_string(i));
    std::vector<float> want;
    for (int a = 0; a < 3; ++a) want.push_back(static_cast<float>(set.cues[i].lidar_xyz[a]));
    for (const float x : one_hot(static_cast<int>(i % 3))) want.push_back(x);
    for (std::size_t c = 0; c < 14; ++c) EXPECT_EQ(bits(v.values[i * 14 + c]), bits(want[c])) << "column " << c;
  }
  for (std::size_t i = 0; i < set.foreground.size(); ++i) {
    SCOPED_TRACE("real point " + std::to_string(i));
    const int scan = set.foreground[i].scan_index;
    std::vector<float> want;
    for (int a = 0; a < 3; ++a) want.push_back(static_cast<float>(frame.sensor_points.xyz(a, scan)));
    want.push_back(frame.sensor_points.intensity[static_cast<std::size_t>(scan)]);
    for (const float x : one_hot(scan % 3)) want.push_back(x);
    for (std::size_t c = 0; c < 15; ++c) EXPECT_EQ(bits(r.values[i * 15 + c]), bits(want[c])) << "column " << c;
    EXPECT_EQ(idx.values[i], static_cast<double>(scan));
  }
}

TEST(MvpNpyRead, AnExportWithoutCuesReadsAsEmptyArrays) {
  const std::vector<std::string> classes(10, "car");
  contracts::Frame frame;
  const npy::Dict d = npy::parse_npy_dict(cues::mvp_npy_bytes(frame, cues::CueSet{}, classes), "empty.npy");
  EXPECT_EQ(d.arrays.at("virtual_points").shape, (std::vector<std::int64_t>{0, 14}));
  EXPECT_EQ(d.arrays.at("real_points").shape, (std::vector<std::int64_t>{0, 15}));
  EXPECT_EQ(d.arrays.at("real_points_indice").shape, (std::vector<std::int64_t>{0}));
  EXPECT_TRUE(d.arrays.at("virtual_points").values.empty());
}

}  // namespace

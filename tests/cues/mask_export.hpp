#pragma once
// Test helpers for the mask sources and the cue cache: the generator's mask files written out as
// a COCO results dict (images matched by token or by file name, compressed and uncompressed RLE,
// annotations in reverse score order), masks flattened as a PNG holds them, and a bitwise
// comparison of cue sets.
#include <bit>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "src/contracts/frame.hpp"
#include "src/masks/coco_masks.hpp"
#include "src/cues/generator.hpp"
#include "src/masks/mask_file.hpp"

namespace sot::testing {

/// frames[i].cameras[c] has the masks files[i][c].
inline nlohmann::json coco_dict_of(const std::vector<contracts::Frame>& frames, const std::vector<std::vector<masks::MaskFile>>& files) {
  nlohmann::json images = nlohmann::json::array(), annotations = nlohmann::json::array(), categories = nlohmann::json::array();
  std::map<std::string, int> category_of;
  int image_id = 100, annotation_id = 1;
  for (std::size_t i = 0; i < frames.size(); ++i)
    for (std::size_t c = 0; c < frames[i].cameras.size(); ++c) {
      const auto& cam = frames[i].cameras[c];
      // Every other image is named by its sample_data token, the rest by a path ending in the file name.
      const std::string name = image_id % 2 == 0 ? cam.sample_data_token.str() : "samples/" + cam.channel + "/" + masks::base_name(cam.image_path);
      images.push_back({{"id", image_id}, {"file_name", name}, {"width", cam.width}, {"height", cam.height}});
      const auto& instances = files[i][c].instances;
      for (std::size_t m = instances.size(); m-- > 0;) {  // lowest score first: the reader sorts
        const auto& inst = instances[m];
        auto [it, added] = category_of.emplace(inst.label, static_cast<int>(category_of.size()) + 1);
        if (added) categories.push_back({{"id", it->second}, {"name", inst.label}});
        nlohmann::json seg{{"size", {inst.rle.height, inst.rle.width}}};
        if (m % 2 == 0) seg["counts"] = masks::to_coco_string(inst.rle);
        else seg["counts"] = inst.rle.counts;
        annotations.push_back({{"id", annotation_id++}, {"image_id", image_id}, {"category_id", it->second}, {"score", inst.score},
                               {"segmentation", seg}, {"iscrowd", 0}});
      }
      ++image_id;
    }
  return {{"images", images}, {"categories", categories}, {"annotations", annotations}};
}

/// The masks as an instance-id image holds them: each pixel kept by the first mask covering it.
inline masks::MaskFile flattened(const masks::MaskFile& file) {
  masks::MaskFile out = file;
  cv::Mat1b taken(file.height, file.width, std::uint8_t{0});
  for (auto& inst : out.instances) {
    cv::Mat1b m = masks::decode(inst.rle);
    m.setTo(0, taken);
    taken.setTo(1, m);
    inst.rle = masks::encode(m);
    inst.box_xyxy = masks::box_of(inst.rle);
  }
  return out;
}

inline bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
inline bool same_bits(float a, float b) { return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b); }

/// Every field of every cue, mask summary and foreground point, bit for bit.
inline void expect_identical(const cues::CueSet& a, const cues::CueSet& b) {
  ASSERT_EQ(a.cues.size(), b.cues.size());
  ASSERT_EQ(a.masks.size(), b.masks.size());
  ASSERT_EQ(a.foreground.size(), b.foreground.size());
  for (std::size_t i = 0; i < a.cues.size(); ++i) {
    const auto &x = a.cues[i], &y = b.cues[i];
    bool same = x.camera == y.camera && x.mask == y.mask && x.source_point == y.source_point && x.px == y.px && x.py == y.py &&
                same_bits(x.depth, y.depth);
    for (int k = 0; k < 3; ++k) same = same && same_bits(x.lidar_xyz[k], y.lidar_xyz[k]) && same_bits(x.global_xyz[k], y.global_xyz[k]);
    ASSERT_TRUE(same) << "cue " << i;
  }
  for (std::size_t i = 0; i < a.masks.size(); ++i) {
    const auto &x = a.masks[i], &y = b.masks[i];
    ASSERT_TRUE(x.camera == y.camera && x.mask == y.mask && x.label == y.label && x.annotation == y.annotation && same_bits(x.score, y.score) &&
                x.lidar_points == y.lidar_points && same_bits(x.range_m, y.range_m) && x.cues == y.cues)
        << "mask " << i;
  }
  for (std::size_t i = 0; i < a.foreground.size(); ++i)
    ASSERT_TRUE(a.foreground[i].scan_index == b.foreground[i].scan_index && a.foreground[i].camera == b.foreground[i].camera &&
                a.foreground[i].mask == b.foreground[i].mask)
        << "foreground point " << i;
}

}  // namespace sot::testing

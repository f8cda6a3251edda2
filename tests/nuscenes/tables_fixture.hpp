#pragma once
// Test helpers for the table reader/writer: random but consistent in-memory tables, a scratch
// folder, file edits, and exact record comparison (bitwise for doubles).
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "datasets/nuscenes/records.hpp"
#include "datasets/nuscenes/tables_io.hpp"
#include "src/core/error.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/input_error.hpp"

namespace sot::nuscenes::testing {

struct TableSizes {
  int logs = 2, scenes = 3, samples_per_scene = 4, sweeps_per_sample = 2, instances_per_scene = 3;
};

inline double random_double(std::mt19937_64& rng) {
  switch (rng() % 8) {
    case 0: return 0.0;
    case 1: return static_cast<double>(static_cast<int>(rng() % 2001) - 1000);  // integral
    case 2: return std::ldexp(static_cast<double>(rng() >> 11), -static_cast<int>(rng() % 80));  // full mantissa
    case 3: return -1e-7 * static_cast<double>(rng() % 1000);
    case 4: return 1e300 * static_cast<double>(rng() % 10 + 1);
    default: return std::uniform_real_distribution<double>(-2000.0, 2000.0)(rng);
  }
}

/// Consistent tables (every link valid, chains in order) with random field values.
inline Tables make_tables(std::uint64_t seed, const TableSizes& n = {}) {
  std::mt19937_64 rng(seed);
  const auto tok = [seed](const char* space, std::size_t i) { return make_token(space, seed * 1000003 + i); };
  const auto quat = [&] {  // a unit quaternion (the reader checks) with full-mantissa components
    Quat q;
    for (double& v : q) v = std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double& v : q) v /= norm;
    return q;
  };
  const auto vec = [&] {
    Vec3 v;
    for (double& x : v) x = random_double(rng);
    return v;
  };
  Tables t;
  for (int i = 0; i < n.logs; ++i) {
    t.log.push_back({tok("log", i), "n015-2018-07-24-11-22-45+0800", "n015", "2018-07-24",
                     i % 2 ? "singapore-onenorth" : "boston-seaport \"quoted\" \\ back\\slash \n new line \t ü"});
  }
  const char* channels[] = {"LIDAR_TOP", "CAM_FRONT", "RADAR_FRONT"};
  const char* modalities[] = {"lidar", "camera", "radar"};
  for (int i = 0; i < 3; ++i) t.sensor.push_back({tok("sensor", i), channels[i], modalities[i]});
  for (int i = 0; i < n.logs * 3; ++i) {
    CalibratedSensor c;
    c.token = tok("calibrated_sensor", i);
    c.sensor_token = t.sensor[i % 3].token;
    c.translation = vec();
    c.rotation = quat();
    if (i % 3 == 1) {
      Eigen::Matrix3d k;
      for (int r = 0; r < 3; ++r)
        for (int col = 0; col < 3; ++col) k(r, col) = random_double(rng);
      c.camera_intrinsic = k;
    }
    t.calibrated_sensor.push_back(c);
  }
  for (int i = 0; i < 4; ++i) {
    Category c{tok("category", i), "vehicle.car." + std::to_string(i), "desc " + std::to_string(i), std::nullopt};
    if (i % 2) c.index = i * 7;
    t.category.push_back(c);
  }
  for (int i = 0; i < 3; ++i) t.attribute.push_back({tok("attribute", i), "vehicle.moving", "attr"});
  for (int i = 1; i <= 4; ++i) t.visibility.push_back({std::to_string(i), "v" + std::to_string(i), "visibility"});

  std::int64_t clock = 1532402927647951;
  for (int s = 0; s < n.scenes; ++s) {
    Scene scene;
    scene.token = tok("scene", s);
    scene.name = "scene-" + std::to_string(1000 + s);
    scene.description = "Night, rain";
    scene.log_token = t.log[s % n.logs].token;
    scene.nbr_samples = n.samples_per_scene;
    const std::size_t first_sample = t.sample.size();
    for (int k = 0; k < n.samples_per_scene; ++k) {
      Sample sm;
      sm.token = tok("sample", t.sample.size());
      sm.timestamp = clock += 500000;
      sm.scene_token = scene.token;
      t.sample.push_back(sm);
    }
    for (std::size_t k = first_sample; k < t.sample.size(); ++k) {
      if (k > first_sample) t.sample[k].prev = t.sample[k - 1].token;
      if (k + 1 < t.sample.size()) t.sample[k].next = t.sample[k + 1].token;
    }
    scene.first_sample_token = t.sample[first_sample].token;
    scene.last_sample_token = t.sample.back().token;
    t.scene.push_back(scene);
    // sample_data: per channel a chain over all samples of the scene, sweeps in between.
    for (int ch = 0; ch < 3; ++ch) {
      const std::size_t first = t.sample_data.size();
      for (std::size_t k = first_sample; k < t.sample.size(); ++k) {
        for (int w = 0; w <= n.sweeps_per_sample; ++w) {
          SampleData d;
          d.token = tok("sample_data", t.sample_data.size());
          d.sample_token = t.sample[k].token;
          d.calibrated_sensor_token = t.calibrated_sensor[(s % n.logs) * 3 + ch].token;
          d.timestamp = t.sample[k].timestamp + w * 50000 + ch;
          d.is_key_frame = w == 0;
          d.fileformat = ch == 1 ? "jpg" : "pcd";
          d.width = ch == 1 ? 1600 : 0;
          d.height = ch == 1 ? 900 : 0;
          d.filename = std::string(w == 0 ? "samples/" : "sweeps/") + channels[ch] + "/n015__" + channels[ch] + "__" +
                       std::to_string(d.timestamp) + (ch == 1 ? ".jpg" : ".pcd.bin");
          EgoPose e{tok("ego_pose", t.ego_pose.size()), d.timestamp, vec(), quat()};
          d.ego_pose_token = e.token;
          t.ego_pose.push_back(e);
          t.sample_data.push_back(d);
        }
      }
      for (std::size_t k = first; k < t.sample_data.size(); ++k) {
        if (k > first) t.sample_data[k].prev = t.sample_data[k - 1].token;
        if (k + 1 < t.sample_data.size()) t.sample_data[k].next = t.sample_data[k + 1].token;
      }
    }
    for (int i = 0; i < n.instances_per_scene; ++i) {
      Instance inst;
      inst.token = tok("instance", t.instance.size());
      inst.category_token = t.category[rng() % t.category.size()].token;
      const std::size_t first = t.sample_annotation.size();
      const std::size_t begin = first_sample + rng() % static_cast<std::size_t>(n.samples_per_scene);
      for (std::size_t k = begin; k < t.sample.size(); ++k) {
        SampleAnnotation a;
        a.token = tok("sample_annotation", t.sample_annotation.size());
        a.sample_token = t.sample[k].token;
        a.instance_token = inst.token;
        for (std::size_t at = 0, m = rng() % 3; at < m; ++at) a.attribute_tokens.push_back(t.attribute[at].token);
        a.visibility_token = rng() % 5 == 0 ? "" : std::to_string(1 + rng() % 4);
        a.translation = vec();
        a.size = vec();
        a.rotation = quat();
        a.num_lidar_pts = static_cast<int>(rng() % 500);
        a.num_radar_pts = static_cast<int>(rng() % 5);
        t.sample_annotation.push_back(a);
      }
      for (std::size_t k = first; k < t.sample_annotation.size(); ++k) {
        if (k > first) t.sample_annotation[k].prev = t.sample_annotation[k - 1].token;
        if (k + 1 < t.sample_annotation.size()) t.sample_annotation[k].next = t.sample_annotation[k + 1].token;
      }
      inst.nbr_annotations = static_cast<int>(t.sample_annotation.size() - first);
      inst.first_annotation_token = t.sample_annotation[first].token;
      inst.last_annotation_token = t.sample_annotation.back().token;
      t.instance.push_back(inst);
    }
  }
  return t;
}

using sot::testing::ScratchDir;  // tests/support/scratch_dir.hpp

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

/// Replaces the first occurrence of `from` (which must exist) in a file.
inline void edit_file(const std::filesystem::path& p, const std::string& from, const std::string& to) {
  std::string text = read_text(p);
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << "not in " << p << ": " << from;
  text.replace(at, from.size(), to);
  write_text(p, text);
}

inline bool same(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
template <std::size_t N>
bool same(const std::array<double, N>& a, const std::array<double, N>& b) {
  for (std::size_t i = 0; i < N; ++i)
    if (!same(a[i], b[i])) return false;
  return true;
}
inline bool same(const std::optional<Eigen::Matrix3d>& a, const std::optional<Eigen::Matrix3d>& b) {
  if (a.has_value() != b.has_value()) return false;
  if (!a) return true;
  for (int i = 0; i < 9; ++i)
    if (!same(a->data()[i], b->data()[i])) return false;
  return true;
}

// Field-by-field equality of every record, indices included.
inline bool same(const Log& a, const Log& b) {
  return a.token == b.token && a.logfile == b.logfile && a.vehicle == b.vehicle && a.date_captured == b.date_captured &&
         a.location == b.location;
}
inline bool same(const Scene& a, const Scene& b) {
  return a.token == b.token && a.name == b.name && a.description == b.description && a.log_token == b.log_token &&
         a.first_sample_token == b.first_sample_token && a.last_sample_token == b.last_sample_token &&
         a.nbr_samples == b.nbr_samples && a.log_index == b.log_index && a.first_sample_index == b.first_sample_index &&
         a.last_sample_index == b.last_sample_index;
}
inline bool same(const Sample& a, const Sample& b) {
  return a.token == b.token && a.timestamp == b.timestamp && a.scene_token == b.scene_token && a.prev == b.prev &&
         a.next == b.next && a.scene_index == b.scene_index && a.prev_index == b.prev_index &&
         a.next_index == b.next_index;
}
inline bool same(const Sensor& a, const Sensor& b) {
  return a.token == b.token && a.channel == b.channel && a.modality == b.modality;
}
inline bool same(const CalibratedSensor& a, const CalibratedSensor& b) {
  return a.token == b.token && a.sensor_token == b.sensor_token && same(a.translation, b.translation) &&
         same(a.rotation, b.rotation) && same(a.camera_intrinsic, b.camera_intrinsic) && a.sensor_index == b.sensor_index;
}
inline bool same(const EgoPose& a, const EgoPose& b) {
  return a.token == b.token && a.timestamp == b.timestamp && same(a.translation, b.translation) &&
         same(a.rotation, b.rotation);
}
inline bool same(const SampleData& a, const SampleData& b) {
  return a.token == b.token && a.sample_token == b.sample_token && a.ego_pose_token == b.ego_pose_token &&
         a.calibrated_sensor_token == b.calibrated_sensor_token && a.prev == b.prev && a.next == b.next &&
         a.timestamp == b.timestamp && a.filename == b.filename && a.fileformat == b.fileformat && a.width == b.width &&
         a.height == b.height && a.is_key_frame == b.is_key_frame && a.sample_index == b.sample_index &&
         a.ego_pose_index == b.ego_pose_index && a.calibrated_sensor_index == b.calibrated_sensor_index &&
         a.prev_index == b.prev_index && a.next_index == b.next_index;
}
inline bool same(const Category& a, const Category& b) {
  return a.token == b.token && a.name == b.name && a.description == b.description && a.index == b.index;
}
inline bool same(const Attribute& a, const Attribute& b) {
  return a.token == b.token && a.name == b.name && a.description == b.description;
}
inline bool same(const Visibility& a, const Visibility& b) {
  return a.token == b.token && a.level == b.level && a.description == b.description;
}
inline bool same(const Instance& a, const Instance& b) {
  return a.token == b.token && a.category_token == b.category_token && a.first_annotation_token == b.first_annotation_token &&
         a.last_annotation_token == b.last_annotation_token && a.nbr_annotations == b.nbr_annotations &&
         a.category_index == b.category_index && a.first_annotation_index == b.first_annotation_index &&
         a.last_annotation_index == b.last_annotation_index;
}
inline bool same(const SampleAnnotation& a, const SampleAnnotation& b) {
  return a.token == b.token && a.sample_token == b.sample_token && a.instance_token == b.instance_token &&
         a.prev == b.prev && a.next == b.next && a.attribute_tokens == b.attribute_tokens &&
         a.visibility_token == b.visibility_token && same(a.translation, b.translation) && same(a.size, b.size) &&
         same(a.rotation, b.rotation) && a.num_lidar_pts == b.num_lidar_pts && a.num_radar_pts == b.num_radar_pts &&
         a.sample_index == b.sample_index && a.instance_index == b.instance_index && a.prev_index == b.prev_index &&
         a.next_index == b.next_index;
}

template <class Record>
::testing::AssertionResult same_table(const char* name, const std::vector<Record>& a, const std::vector<Record>& b) {
  if (a.size() != b.size()) {
    return ::testing::AssertionFailure() << name << ": " << a.size() << " vs " << b.size() << " records";
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!same(a[i], b[i])) return ::testing::AssertionFailure() << name << ": record " << i << " differs";
  }
  return ::testing::AssertionSuccess();
}

inline void expect_same_tables(const Tables& a, const Tables& b) {
  EXPECT_TRUE(same_table("log", a.log, b.log));
  EXPECT_TRUE(same_table("scene", a.scene, b.scene));
  EXPECT_TRUE(same_table("sample", a.sample, b.sample));
  EXPECT_TRUE(same_table("sensor", a.sensor, b.sensor));
  EXPECT_TRUE(same_table("calibrated_sensor", a.calibrated_sensor, b.calibrated_sensor));
  EXPECT_TRUE(same_table("ego_pose", a.ego_pose, b.ego_pose));
  EXPECT_TRUE(same_table("sample_data", a.sample_data, b.sample_data));
  EXPECT_TRUE(same_table("category", a.category, b.category));
  EXPECT_TRUE(same_table("attribute", a.attribute, b.attribute));
  EXPECT_TRUE(same_table("visibility", a.visibility, b.visibility));
  EXPECT_TRUE(same_table("instance", a.instance, b.instance));
  EXPECT_TRUE(same_table("sample_annotation", a.sample_annotation, b.sample_annotation));
}

template <class Fn>
std::string error_of(Fn&& fn) {
  return sot::testing::input_error_of(std::forward<Fn>(fn));
}

}  // namespace sot::nuscenes::testing

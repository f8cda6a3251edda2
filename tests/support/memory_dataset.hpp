#pragma once
// A dataset of a few keyframes held in memory, implementing the dataset contract
// (src/contracts/dataset.hpp) with no file and no devkit table: one scene in which one car drives
// away from a parked ego along +x at a constant speed, seen by a LiDAR at the origin (points on the
// car's rear and top faces, and a ground grid) and by one front camera. The runner, cue and engine
// tests run on it, so that what they check holds for any dataset, not only for nuScenes' layout.
#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "src/contracts/dataset.hpp"
#include "src/contracts/frame.hpp"
#include "src/core/box.hpp"
#include "src/core/error.hpp"
#include "src/core/token.hpp"

namespace sot::testing {

class MemoryDataset : public contracts::Dataset {
 public:
  static constexpr std::size_t kKeyframes = 8;
  static constexpr double kSpeed = 1.0;  ///< [m per keyframe] along +x
  static constexpr int kCameraWidth = 320, kCameraHeight = 180;  ///< the front camera's image [pixels]
  inline static const std::string kScene = "scene-memory";

  const std::string& root() const override { return root_; }

  /// The car's box in keyframe k.
  static Box car_box(std::size_t k) {
    return Box::from_yaw({12.0 + kSpeed * static_cast<double>(k), 0.0, 0.8}, {1.9, 4.5, 1.6}, 0.0);
  }

  contracts::TrackletSet tracklets(const contracts::Selection& selection) const override {
    if (selection.split != "all" && selection.split != "custom")
      throw InputError("", "split " + selection.split, "the memory dataset has the splits all and custom only");
    contracts::TrackletSet set;
    set.fingerprint.version = "memory";
    set.fingerprint.split = selection.split;
    set.fingerprint.rule = "every keyframe of the one car";
    set.fingerprint.category_order = {"Car"};
    const auto named = [](const std::vector<std::string>& list, const std::string& name) {
      return std::find(list.begin(), list.end(), name) != list.end();
    };
    for (const std::string& c : selection.categories)
      if (c != "Car") throw InputError("", "category " + c, "the memory dataset tracks Car only");
    const bool wanted = selection.split == "all" || named(selection.scene_names, kScene);
    set.fingerprint.per_category["Car"] = {};
    if (!wanted) return set;
    contracts::Tracklet t;
    t.instance_token = make_token("instance", 1);
    t.category = "Car";
    t.category_name = "vehicle.car";
    t.scene_name = kScene;
    for (std::size_t k = 0; k < kKeyframes; ++k) {
      contracts::TrackletFrame f;
      f.keyframe = k;
      f.sample_token = sample_token(k);
      f.annotation_token = annotation_token(k);
      f.timestamp = timestamp(k);
      f.gt_box = car_box(k);
      f.num_lidar_pts = static_cast<int>(car_points(k).cols());
      f.ego_distance = f.gt_box.center.norm();
      t.frames.push_back(f);
    }
    set.fingerprint.per_category["Car"] = {1, static_cast<long>(kKeyframes)};
    set.tracklets.push_back(std::move(t));
    return set;
  }

  std::vector<contracts::Keyframe> keyframes(const std::vector<std::string>& scene_names) const override {
    std::vector<contracts::Keyframe> out;
    for (const std::string& name : scene_names) {
      if (name != kScene) continue;
      for (std::size_t k = 0; k < kKeyframes; ++k) out.push_back({k, sample_token(k), timestamp(k), annotations(k)});
    }
    return out;
  }

  contracts::Frame frame(std::size_t keyframe, bool points) const override {
    check(keyframe);
    contracts::Frame f;
    f.sample_token = sample_token(keyframe);
    f.lidar_token = make_token("lidar", keyframe);
    f.timestamp = timestamp(keyframe);
    f.lidar_path = "memory/lidar/" + std::to_string(keyframe);
    if (points) {
      PointCloud scan;
      const Eigen::Matrix3Xd car = car_points(keyframe);
      const Eigen::Matrix3Xd ground = ground_points();
      scan.xyz.resize(3, car.cols() + ground.cols());
      scan.xyz << car, ground;
      contracts::set_raw_points(f, scan);
    }
    contracts::CameraView cam;
    cam.channel = "CAM_FRONT";
    cam.sample_data_token = make_token("camera", keyframe);
    cam.timestamp = timestamp(keyframe);
    cam.intrinsic << 200, 0, 160, 0, 200, 90, 0, 0, 1;
    Eigen::Matrix3d camera2ego;  // columns: the camera's x (right), y (down), z (forward) in the ego frame
    camera2ego << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    cam.sensor2ego = Transform::Identity();
    cam.sensor2ego.linear() = camera2ego;
    cam.sensor2ego.translation() = Eigen::Vector3d(1.5, 0.0, 1.5);
    cam.width = kCameraWidth;
    cam.height = kCameraHeight;
    f.cameras.push_back(cam);
    return f;
  }

  std::vector<contracts::AnnotatedBox> annotations(std::size_t keyframe) const override {
    check(keyframe);
    return {{annotation_token(keyframe), car_box(keyframe), "vehicle.car", static_cast<int>(car_points(keyframe).cols()), "Car"}};
  }

  std::string mask_label(const std::string& category) const override { return category == "vehicle.car" ? "car" : ""; }

  std::size_t keyframe_of(const Token& token) const override {
    for (std::size_t k = 0; k < kKeyframes; ++k)
      if (sample_token(k) == token) return k;
    throw InputError("", token.str(), "not a keyframe of the memory dataset");
  }

  contracts::ImageSize smallest_camera_image() const override { return {kCameraWidth, kCameraHeight}; }

  /// The points of the car's rear face (towards the sensor) and top face, 0.2 m apart.
  static Eigen::Matrix3Xd car_points(std::size_t k) {
    const Box b = car_box(k);
    std::vector<Eigen::Vector3d> p;
    const double rear = b.center.x() - 0.5 * b.length(), top = b.center.z() + 0.5 * b.wlh.z() - 0.01;
    for (double y = -0.9; y <= 0.9; y += 0.2)
      for (double z = 0.1; z <= 1.5; z += 0.2) p.push_back({rear + 0.01, y, z});
    for (double x = rear + 0.1; x < rear + 4.4; x += 0.4)
      for (double y = -0.8; y <= 0.8; y += 0.4) p.push_back({x, y, top});
    Eigen::Matrix3Xd out(3, static_cast<Eigen::Index>(p.size()));
    for (std::size_t i = 0; i < p.size(); ++i) out.col(static_cast<Eigen::Index>(i)) = p[i];
    return out;
  }

 private:
  static Token sample_token(std::size_t k) { return make_token("sample", k); }
  static Token annotation_token(std::size_t k) { return make_token("annotation", k); }
  static std::int64_t timestamp(std::size_t k) { return 1'000'000 + static_cast<std::int64_t>(k) * 500'000; }
  static Eigen::Matrix3Xd ground_points() {
    std::vector<Eigen::Vector3d> p;
    for (double x = -20; x <= 40; x += 2)
      for (double y = -20; y <= 20; y += 2) p.push_back({x, y, 0.0});
    Eigen::Matrix3Xd out(3, static_cast<Eigen::Index>(p.size()));
    for (std::size_t i = 0; i < p.size(); ++i) out.col(static_cast<Eigen::Index>(i)) = p[i];
    return out;
  }
  static void check(std::size_t keyframe) {
    if (keyframe >= kKeyframes)
      throw InputError("", "keyframe " + std::to_string(keyframe), "not a keyframe of the memory dataset (it has " + std::to_string(kKeyframes) + ")");
  }

  std::string root_ = "memory";
};

}  // namespace sot::testing

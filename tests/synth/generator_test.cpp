// The generated `tiny` dataset opens with the reader like real nuScenes; every annotation's
// num_lidar_pts equals an independent recount from the .pcd.bin files and the tables; masks decode
// to the sizes written; generation is deterministic on any thread count; presets reject unknown keys.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>

#include <unistd.h>

#include <opencv2/imgcodecs.hpp>

#include "datasets/nuscenes/dataset.hpp"
#include "datasets/nuscenes/protocol_data.hpp"
#include "datasets/synth/config.hpp"
#include "datasets/synth/generator.hpp"
#include "datasets/synth/rig.hpp"
#include "src/core/atomic_file.hpp"
#include "src/core/box.hpp"
#include "src/core/error.hpp"
#include "src/masks/mask_file.hpp"
#include "tests/support/scratch_dir.hpp"

namespace fs = std::filesystem;

namespace {

// The tiny preset, seed 3, generated once per ctest run by the CTest fixture `tiny_dataset`
// (`sotbench generate --preset tiny --seed 3`, tests/CMakeLists.txt) into SOTBENCH_TINY_ROOT.
class TinyDataset : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { dataset_ = new sot::nuscenes::Dataset(sot::nuscenes::Dataset::open(root_, "v1.0-synth-tiny")); }
  static void TearDownTestSuite() { delete dataset_; }
  static inline const std::string root_ = SOTBENCH_TINY_ROOT;
  static sot::nuscenes::Dataset* dataset_;
};
sot::nuscenes::Dataset* TinyDataset::dataset_ = nullptr;

TEST_F(TinyDataset, LoadsWithTheReaderLikeRealNuScenes) {
  const auto& t = dataset_->tables();
  EXPECT_EQ(t.scene.size(), 2u);
  EXPECT_EQ(t.sample.size(), 20u);
  EXPECT_EQ(t.sample_data.size(), 20u * 7);
  EXPECT_EQ(t.ego_pose.size(), t.sample_data.size());
  EXPECT_EQ(t.category.size(), 23u);
  EXPECT_EQ(t.visibility.size(), 4u);
  EXPECT_GT(t.sample_annotation.size(), 100u);
  // Scene names are official val names; the log says the data is synthetic.
  const auto& val = sot::nuscenes::official_splits().at("val");
  for (const auto& s : t.scene) {
    EXPECT_NE(std::find(val.begin(), val.end(), s.name), val.end()) << s.name;
    EXPECT_EQ(s.nbr_samples, 10);
  }
  EXPECT_EQ(t.log.at(0).location, "synthetic-city");
  // The devkit's extra table: one map record linking every log.
  const auto map = nlohmann::json::parse(sot::read_file(root_ + "/v1.0-synth-tiny/map.json"));
  ASSERT_EQ(map.size(), 1u);
  EXPECT_EQ(map[0].at("log_tokens").size(), t.log.size());
  EXPECT_EQ(map[0].at("log_tokens")[0].get<std::string>(), t.log[0].token.str());
  EXPECT_NE(t.log.at(0).logfile.find("synth-tiny-3"), std::string::npos);
  // Every sample has a LIDAR_TOP and six camera keyframes; each sample_data its own ego pose at its timestamp.
  for (sot::nuscenes::Index s = 0; s < static_cast<sot::nuscenes::Index>(t.sample.size()); ++s) {
    const auto lidar = dataset_->keyframe(s, sot::nuscenes::kLidarChannel);
    ASSERT_NE(lidar, sot::nuscenes::kNone);
    EXPECT_EQ(t.sample_data[static_cast<std::size_t>(lidar)].timestamp, t.sample[static_cast<std::size_t>(s)].timestamp);
    for (std::size_t c = 0; c < 6; ++c) {
      const auto cam = dataset_->keyframe(s, sot::nuscenes::taxonomy().camera_channels[c]);
      ASSERT_NE(cam, sot::nuscenes::kNone);
      const auto& sd = t.sample_data[static_cast<std::size_t>(cam)];
      EXPECT_EQ(sd.timestamp - t.sample[static_cast<std::size_t>(s)].timestamp, sot::synth::nuscenes_rig().cameras[c].timestamp_offset_us);
      EXPECT_EQ(t.ego_pose[static_cast<std::size_t>(sd.ego_pose_index)].timestamp, sd.timestamp);
      EXPECT_EQ(sd.width, 1600);
      EXPECT_EQ(sd.height, 900);
    }
  }
  for (const auto& a : t.sample_annotation) {
    ASSERT_FALSE(a.visibility_token.empty());
    EXPECT_GE(a.visibility_token[0], '1');
    EXPECT_LE(a.visibility_token[0], '4');
  }
}

// The recount reads the files back and moves the points with the tables' own transforms.
TEST_F(TinyDataset, EveryNumLidarPtsEqualsAnIndependentRecount) {
  const auto& t = dataset_->tables();
  std::map<sot::nuscenes::Index, Eigen::Matrix3Xd> clouds;
  long nonzero = 0;
  for (const auto& a : t.sample_annotation) {
    const auto lidar = dataset_->keyframe(a.sample_index, sot::nuscenes::kLidarChannel);
    auto it = clouds.find(lidar);
    if (it == clouds.end()) {
      const auto& sd = t.sample_data[static_cast<std::size_t>(lidar)];
      const auto& cs = t.calibrated_sensor[static_cast<std::size_t>(sd.calibrated_sensor_index)];
      const auto& ep = t.ego_pose[static_cast<std::size_t>(sd.ego_pose_index)];
      const sot::PointCloud raw = sot::read_pcd_bin(root_ + "/" + sd.filename);
      const sot::Transform T = sot::make_transform(ep.translation, ep.rotation) * sot::make_transform(cs.translation, cs.rotation);
      Eigen::Matrix3Xd g(3, raw.size());
      for (Eigen::Index i = 0; i < raw.size(); ++i) g.col(i) = T * raw.xyz.col(i);
      it = clouds.emplace(lidar, std::move(g)).first;
    }
    sot::Box box;
    box.center = Eigen::Vector3d(a.translation[0], a.translation[1], a.translation[2]);
    box.wlh = Eigen::Vector3d(a.size[0], a.size[1], a.size[2]);
    box.orientation = sot::quaternion_wxyz(a.rotation);
    EXPECT_EQ(sot::count_points_in_box(box, it->second), a.num_lidar_pts) << a.token.str();
    // The same through the project's reader.
    EXPECT_EQ(sot::count_points_in_box(box, dataset_->load_lidar_global(lidar).xyz), a.num_lidar_pts);
    nonzero += a.num_lidar_pts > 0;
  }
  EXPECT_GT(nonzero, 50);
}

TEST_F(TinyDataset, ScansHaveTheRealLayout) {
  const auto& t = dataset_->tables();
  for (const auto& sd : t.sample_data) {
    if (sd.fileformat != "pcd") continue;
    EXPECT_EQ(fs::file_size(root_ + "/" + sd.filename), 34688u * 20u);
    const sot::PointCloud c = sot::read_pcd_bin(root_ + "/" + sd.filename);
    for (Eigen::Index i = 0; i < c.size(); ++i) ASSERT_EQ(c.ring[static_cast<std::size_t>(i)], static_cast<float>(i % 32));
  }
}

TEST_F(TinyDataset, MasksAndImagesDecodeToTheSizesWritten) {
  const auto& t = dataset_->tables();
  int files = 0, instances = 0;
  for (const auto& sd : t.sample_data) {
    if (sd.fileformat != "jpg") continue;
    const sot::masks::MaskFile m = sot::masks::read_mask_file(root_ + "/" + sot::masks::mask_path_for(sd.filename.str()));
    EXPECT_EQ(m.sample_data_token, sd.token.str());
    EXPECT_EQ(m.width, sd.width);
    EXPECT_EQ(m.height, sd.height);
    for (std::size_t i = 0; i < m.instances.size(); ++i) {
      const cv::Mat1b mask = sot::masks::decode(m.instances[i].rle);
      EXPECT_EQ(mask.cols, 1600);
      EXPECT_EQ(mask.rows, 900);
      if (i > 0) {
        EXPECT_GE(m.instances[i - 1].score, m.instances[i].score);
      }
      ++instances;
    }
    const cv::Mat image = cv::imread(root_ + "/" + sd.filename);
    EXPECT_EQ(image.cols, 1600);
    EXPECT_EQ(image.rows, 900);
    ++files;
  }
  EXPECT_EQ(files, 120);
  EXPECT_GT(instances, 50);
}

// The segmentor's second run, on the 800x450 images (output.segmentor_sizes' default): one file per
// camera image under masks@800x450/, at that size, naming the same sample_data; the report counts
// every set's files, masks and bytes on disk.
TEST_F(TinyDataset, MaskSetsAreWrittenAtTheirSizes) {
  const auto& t = dataset_->tables();
  long files = 0, instances = 0;
  std::uintmax_t bytes = 0;
  for (const auto& sd : t.sample_data) {
    if (sd.fileformat != "jpg") continue;
    const std::string path = root_ + "/" + sot::masks::mask_path_for(sd.filename.str(), 800, 450);
    ASSERT_EQ(path.find(root_ + "/masks@800x450/"), 0u) << path;
    const sot::masks::MaskFile m = sot::masks::read_mask_file(path);
    EXPECT_EQ(m.sample_data_token, sd.token.str());
    EXPECT_EQ(m.width, 800);
    EXPECT_EQ(m.height, 450);
    for (const auto& inst : m.instances) {
      const cv::Mat1b mask = sot::masks::decode(inst.rle);
      EXPECT_EQ(mask.cols, 800);
      EXPECT_EQ(mask.rows, 450);
      EXPECT_LE(inst.box_xyxy[2], 800.0f);
      EXPECT_LE(inst.box_xyxy[3], 450.0f);
    }
    ++files;
    instances += static_cast<long>(m.instances.size());
    bytes += fs::file_size(path);
  }
  EXPECT_EQ(files, 120);
  const auto report = nlohmann::json::parse(sot::read_file(root_ + "/generation_report.json"));
  const auto& sets = report.at("mask_sets");
  ASSERT_EQ(sets.size(), 2u);
  EXPECT_EQ(sets[0].at("size"), "1600x900");
  EXPECT_EQ(sets[0].at("folder"), "masks");
  EXPECT_EQ(sets[0].at("files").get<long>(), 120);
  EXPECT_EQ(sets[1].at("size"), "800x450");
  EXPECT_EQ(sets[1].at("folder"), "masks@800x450");
  EXPECT_EQ(sets[1].at("files").get<long>(), files);
  EXPECT_EQ(sets[1].at("masks").get<long>(), instances);
  EXPECT_EQ(sets[1].at("bytes").get<std::uintmax_t>(), bytes);
  EXPECT_GT(sets[1].at("per_keyframe_ms").at("render").get<double>(), 0.0);  // its own masks-only render
  EXPECT_EQ(sets[0].at("per_keyframe_ms").at("render").get<double>(), 0.0);  // shares the cameras' render
  EXPECT_LT(sets[1].at("masks").get<long>(), sets[0].at("masks").get<long>());
}

// The smaller run is a worse segmentor: on the same images with the same seed (common random
// numbers) it finds fewer objects, and it loses the distant and the small ones (pedestrians) far
// more often than the near ones, because their pixels fall under the size thresholds and the
// small-object miss term, which are in that run's pixels. Counted over a generated dataset of 48
// keyframes (288 camera images; about 2 s on 2 threads): every (image, annotated object) pair
// that a mask names, by the object's horizontal range from the camera's ego pose.
TEST(SegmentorRuns, TheSmallerImageMissesMoreDistantAndSmallObjects) {
  auto config = sot::synth::builtin_preset("tiny");
  config.output.scenes = 6;
  config.output.keyframes_per_scene = 8;
  const sot::testing::ScratchDir dir("segmentor-runs");
  sot::synth::GenerationOptions options;
  options.seed = 5;
  options.images = false;
  options.threads = 2;
  options.dataroot = dir.str();
  sot::synth::generate_dataset(config, options);
  const auto dataset = sot::nuscenes::Dataset::open(dir.str(), config.version());
  const auto& t = dataset.tables();
  std::map<std::string, const sot::nuscenes::SampleAnnotation*> annotation;
  for (const auto& a : t.sample_annotation) annotation[a.token.str()] = &a;
  auto category = [&](const sot::nuscenes::SampleAnnotation& a) {
    return t.category[static_cast<std::size_t>(t.instance[static_cast<std::size_t>(a.instance_index)].category_index)].name;
  };
  // Found pairs at [0] 1600x900, [1] 800x450: near (< 20 m), far (>= 40 m), pedestrians (any range), all.
  std::array<long, 2> near{}, far{}, pedestrians{}, all{};
  long only_small = 0;
  for (const auto& sd : t.sample_data) {
    if (sd.fileformat != "jpg") continue;
    const auto& pose = t.ego_pose[static_cast<std::size_t>(sd.ego_pose_index)];
    std::array<std::set<std::string>, 2> found;
    for (std::size_t run = 0; run < 2; ++run) {
      const std::string path = dir.str() + "/" + (run == 0 ? sot::masks::mask_path_for(sd.filename.str()) : sot::masks::mask_path_for(sd.filename.str(), 800, 450));
      for (const auto& inst : sot::masks::read_mask_file(path).instances)
        if (!inst.annotation.empty()) found[run].insert(inst.annotation);
      for (const auto& token : found[run]) {
        const auto& a = *annotation.at(token);
        const double range = std::hypot(a.translation[0] - pose.translation[0], a.translation[1] - pose.translation[1]);
        near[run] += range < 20;
        far[run] += range >= 40;
        pedestrians[run] += category(a).rfind("human.pedestrian.", 0) == 0;
        ++all[run];
      }
    }
    for (const auto& token : found[1]) only_small += found[0].count(token) == 0;
  }
  const auto kept = [](const std::array<long, 2>& n) { return static_cast<double>(n[1]) / static_cast<double>(n[0]); };
  std::cout << "found at 1600x900 -> 800x450: near " << near[0] << " -> " << near[1] << ", far " << far[0] << " -> " << far[1]
            << ", pedestrians " << pedestrians[0] << " -> " << pedestrians[1] << ", all " << all[0] << " -> " << all[1]
            << " (found only at 800x450: " << only_small << ")\n";
  ASSERT_GT(near[0], 200);
  ASSERT_GT(far[0], 100);
  ASSERT_GT(pedestrians[0], 50);  // enough for the kept share (the calibrated pedestrian density: about 75 here)
  EXPECT_LT(all[1], all[0]);
  // Seeds 5-8 gave: near kept 0.99 each, far 0.71-0.84, pedestrians 0.73-0.82.
  EXPECT_GT(kept(near), 0.97);  // near objects: nearly all kept
  EXPECT_LT(kept(far), 0.92);
  EXPECT_LT(kept(far), kept(near) - 0.05);
  EXPECT_LT(kept(pedestrians), 0.9);
}

TEST_F(TinyDataset, ReportMatchesTheTables) {
  const auto report = nlohmann::json::parse(sot::read_file(root_ + "/generation_report.json"));
  EXPECT_EQ(report.at("records").at("sample_annotation").get<std::size_t>(), dataset_->tables().sample_annotation.size());
  EXPECT_EQ(report.at("lidar").at("scans").get<int>(), 20);
  EXPECT_EQ(report.at("lidar").at("min_points_per_ring").get<int>(), 1084);
  EXPECT_EQ(report.at("lidar").at("max_points_per_ring").get<int>(), 1084);
  EXPECT_EQ(report.at("seed").get<int>(), 3);
  EXPECT_TRUE(report.contains("fingerprint_val"));
}

// Annotation noise: sizes are constant per instance; every box, parked ones too, jitters
// from keyframe to keyframe by about the preset's centre / heading noise.
TEST_F(TinyDataset, LabelsJitterAndSizesStayConstantPerInstance) {
  const auto& t = dataset_->tables();
  const auto& noise = sot::synth::builtin_preset("tiny").annotation;
  std::map<sot::Token, std::string> attribute;
  for (const auto& a : t.attribute) attribute[a.token] = a.name;
  std::vector<double> dx, dyaw;
  for (const auto& inst : t.instance) {
    std::vector<const sot::nuscenes::SampleAnnotation*> chain;
    for (sot::nuscenes::Index i = inst.first_annotation_index; i != sot::nuscenes::kNone;
         i = t.sample_annotation[static_cast<std::size_t>(i)].next_index)
      chain.push_back(&t.sample_annotation[static_cast<std::size_t>(i)]);
    for (const auto* a : chain) ASSERT_EQ(a->size, chain.front()->size) << inst.token.str();
    for (std::size_t k = 1; k < chain.size(); ++k) {
      const bool parked = chain[k]->attribute_tokens.size() == 1 && attribute[chain[k]->attribute_tokens[0]] == "vehicle.parked" &&
                          chain[k - 1]->attribute_tokens.size() == 1 && attribute[chain[k - 1]->attribute_tokens[0]] == "vehicle.parked";
      if (!parked) continue;
      dx.push_back(chain[k]->translation[0] - chain[k - 1]->translation[0]);
      dyaw.push_back(sot::wrap_angle(sot::yaw_of(sot::quaternion_wxyz(chain[k]->rotation)) - sot::yaw_of(sot::quaternion_wxyz(chain[k - 1]->rotation))));
    }
  }
  ASSERT_GT(dx.size(), 30u);
  auto rms = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x * x;
    return std::sqrt(s / static_cast<double>(v.size()));
  };
  // The difference of two independent jitters has sd sqrt(2) x the jitter's.
  EXPECT_NEAR(rms(dx), std::sqrt(2.0) * noise.center_sd_m, 0.4 * std::sqrt(2.0) * noise.center_sd_m);
  EXPECT_NEAR(rms(dyaw), std::sqrt(2.0) * noise.yaw_sd_deg * M_PI / 180.0, 0.4 * std::sqrt(2.0) * noise.yaw_sd_deg * M_PI / 180.0);
}

// Box slack: scaling every annotation box by 0.999 / 1.001 moves a small share of the points in
// boxes (real scan 0.3%; boxes drawn at the object's surface moved 4.7%).
TEST_F(TinyDataset, AnnotationBoxesHaveSlack) {
  // The fixture's generation report carries the generator's own count (generator.cpp, box_scaling).
  const auto report = nlohmann::json::parse(sot::read_file(root_ + "/generation_report.json"));
  const auto& s = report.at("box_scaling");
  ASSERT_GT(s.at("points_in_boxes").get<long>(), 1000);
  const double shrink = s.at("share_leaving_at_0.999").get<double>();
  const double grow = s.at("share_entering_at_1.001").get<double>();
  EXPECT_GT(shrink, 0.0);  // a few boundary points still move: the count is live, not a constant
  EXPECT_LT(shrink, 0.015);
  EXPECT_LT(grow, 0.015);
}

// Every file of a tree, path -> bytes.
std::map<std::string, std::string> tree(const std::string& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file() && e.path().filename() != "generation_report.json")
      files[fs::relative(e.path(), root).string()] = sot::read_file(e.path().string());
  return files;
}

TEST(Generator, SamePresetAndSeedGiveByteIdenticalFilesOnAnyThreadCount) {
  auto config = sot::synth::builtin_preset("tiny");
  config.output.scenes = 2;
  config.output.keyframes_per_scene = 3;
  const sot::testing::ScratchDir da("det-a"), db("det-b"), dc("det-c");
  const std::string a = da.str(), b = db.str(), c = dc.str();
  sot::synth::GenerationOptions options;
  options.seed = 11;
  options.images = false;
  options.dataroot = a, options.threads = 1;
  sot::synth::generate_dataset(config, options);
  options.dataroot = b, options.threads = 2;
  sot::synth::generate_dataset(config, options);
  options.dataroot = c, options.threads = 2, options.seed = 12;
  sot::synth::generate_dataset(config, options);
  const sot::testing::ScratchDir dd("det-d");
  const std::string d = dd.str();
  auto native_only = config;
  native_only.output.segmentor_sizes = {"1600x900"};
  options.dataroot = d, options.threads = 2, options.seed = 11;
  sot::synth::generate_dataset(native_only, options);
  const auto ta = tree(a), tb = tree(b), tc = tree(c), td = tree(d);
  EXPECT_GT(ta.size(), 20u);
  EXPECT_TRUE(ta == tb);
  EXPECT_FALSE(ta == tc);  // another seed, another dataset
  // The 800x450 set is in the comparison; without it, every other file is the same bytes (its run
  // takes no draw from the full-size run's streams).
  std::size_t set_files = 0;
  auto without_set = ta;
  for (auto it = without_set.begin(); it != without_set.end();)
    if (it->first.rfind("masks@800x450/", 0) == 0) ++set_files, it = without_set.erase(it);
    else ++it;
  EXPECT_EQ(set_files, 2u * 3u * 6u);
  EXPECT_TRUE(without_set == td);
}

TEST(Presets, BuiltinPresetsParse) {
  for (const auto& name : {"tiny", "mini", "val", "trainval-meta", "train"}) {
    const auto c = sot::synth::builtin_preset(name);
    EXPECT_EQ(c.preset, name);
    EXPECT_EQ(c.version(), std::string("v1.0-synth-") + name);
  }
  EXPECT_EQ(sot::synth::builtin_preset("mini").output.scenes, 10);
  EXPECT_EQ(sot::synth::builtin_preset("val").output.scenes, 150);
  EXPECT_TRUE(sot::synth::builtin_preset("trainval-meta").output.tables_only);
  EXPECT_EQ(sot::synth::builtin_preset("train").output.scene_names, "train_track");  // `sotbench train`'s data
  EXPECT_FALSE(sot::synth::builtin_preset("train").output.images);
}

TEST(Presets, UnknownKeysAreRejectedByName) {
  auto expect_error = [](const nlohmann::json& j, const std::string& where, const std::string& problem) {
    try {
      sot::synth::config_from_json(j, "p.json");
      ADD_FAILURE() << "no error for " << j.dump();
    } catch (const sot::InputError& e) {
      EXPECT_EQ(e.file(), "p.json");
      EXPECT_EQ(e.where(), where);
      EXPECT_EQ(e.problem(), problem);
    }
  };
  expect_error({{"preset", "x"}, {"world", {{"lane_widht_m", 3.0}}}}, "world.lane_widht_m",
               "unknown key 'lane_widht_m' (did you mean 'lane_width_m'?)");
  expect_error({{"preset", "x"}, {"colour", 1}}, "colour", "unknown key 'colour'");
  expect_error({{"preset", "x"}, {"lidar", {{"rings", "many"}}}}, "lidar.rings", "wrong type: expected an integer, got a string");
  expect_error({{"preset", "x"}, {"output", {{"scenes", 0}}}}, "output.scenes", "0 is out of range (must be 1..100000)");
  expect_error({{"preset", "x"}, {"segmentor", {{"miss_base", 1.5}}}}, "segmentor.miss_base", "1.5 is out of range (must be 0..1)");
  expect_error({{"preset", "x"}, {"world", {{"vehicle_mix", {1, 1}}}}}, "world.vehicle_mix", "has 2 elements, expected 6");
  expect_error({{"output", {{"scenes", 1}}}}, "", "missing field \"preset\"");
  // output.segmentor_sizes: WxH sizes within the camera images, none twice, the cameras' own among them.
  const auto sizes = [](nlohmann::json list) { return nlohmann::json{{"preset", "x"}, {"output", {{"segmentor_sizes", std::move(list)}}}}; };
  expect_error(sizes({"1600x900", "800by450"}), "output.segmentor_sizes[1]", "expected WIDTHxHEIGHT, e.g. 800x450, got \"800by450\"");
  expect_error(sizes({"1600x900", "0x450"}), "output.segmentor_sizes[1]", "expected WIDTHxHEIGHT, e.g. 800x450, got \"0x450\"");
  expect_error(sizes({"1600x900", "3200x1800"}), "output.segmentor_sizes[1]",
               "3200x1800 is larger than the camera images, 1600x900 (the segmentor runs on them or on smaller ones)");
  expect_error(sizes({"1600x900", "1600x901"}), "output.segmentor_sizes[1]",
               "1600x901 is larger than the camera images, 1600x900 (the segmentor runs on them or on smaller ones)");
  expect_error(sizes({"1600x900", "800x450", "800x450"}), "output.segmentor_sizes[2]", "\"800x450\" is given twice");
  expect_error(sizes({"800x450"}), "output.segmentor_sizes",
               "must include the cameras' own size 1600x900 (its masks are masks/, the dataset's mask files)");
  expect_error(sizes(nlohmann::json::array()), "output.segmentor_sizes", "has 0 elements, expected at least 1");
  expect_error(sizes({1600}), "output.segmentor_sizes[0]", "wrong type: expected a string, got the integer 1600");
  EXPECT_EQ(sot::synth::config_from_json(sizes({"800x450", "1600x900", "1x1"}), "p.json").output.segmentor_sizes,
            (std::vector<std::string>{"800x450", "1600x900", "1x1"}));
  EXPECT_THROW(sot::synth::builtin_preset("huge"), sot::InputError);
}

TEST(Presets, WrittenConfigReadsBackEqual) {
  for (const auto& name : sot::synth::builtin_preset_names()) {
    const auto c = sot::synth::builtin_preset(name);
    const auto j = sot::synth::to_json(c);
    EXPECT_EQ(sot::synth::config_from_json(j, "x"), c) << name;
  }
  // The defaults printed (sotbench config-defaults generator) read back to the defaults.
  const sot::synth::GeneratorConfig defaults;
  EXPECT_EQ(sot::synth::config_from_json(nlohmann::json::parse(sot::synth::to_json(defaults).dump()), "x"), defaults);
}

}  // namespace

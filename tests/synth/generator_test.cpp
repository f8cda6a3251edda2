// The generated `tiny` dataset opens with the reader like real nuScenes; every annotation's
// num_lidar_pts equals an independent recount from the .pcd.bin files and the tables; masks decode
// to the sizes written; generation is deterministic on any thread count; presets reject unknown keys.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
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
  const auto ta = tree(a), tb = tree(b), tc = tree(c);
  EXPECT_GT(ta.size(), 20u);
  EXPECT_TRUE(ta == tb);
  EXPECT_FALSE(ta == tc);  // another seed, another dataset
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

// Points per annotation (src/cues/point_stats.hpp) and the fit of cues to their own object's box
// (src/cues/association_quality.hpp): counts equal a brute-force recount on the tiny dataset, the
// bins' edges, the Fig. 1 PNG decodes; hand-computed ray cases; the generator's mask files and
// oracle masks name annotations of their own keyframe.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include <opencv2/imgcodecs.hpp>

#include "src/cues/association_quality.hpp"
#include "src/cues/generator.hpp"
#include "src/cues/keyframe_cues.hpp"
#include "src/masks/mask_source.hpp"
#include "src/cues/point_stats.hpp"
#include "src/cues/point_stats_plot.hpp"

namespace {

using namespace sot;

// The devkit rule written out: |x| <= l/2, |y| <= w/2, |z| <= h/2 in the box frame.
int brute_force_count(const Box& box, const Eigen::Matrix3Xd& xyz) {
  const Eigen::Matrix3d r = box.orientation.toRotationMatrix();
  int n = 0;
  for (Eigen::Index i = 0; i < xyz.cols(); ++i) {
    const Eigen::Vector3d q = r.transpose() * (xyz.col(i) - box.center);
    n += std::abs(q.x()) <= box.wlh.y() / 2 && std::abs(q.y()) <= box.wlh.x() / 2 && std::abs(q.z()) <= box.wlh.z() / 2;
  }
  return n;
}

class TinyPointStats : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dataset_ = new nuscenes::Dataset(nuscenes::Dataset::open(SOTBENCH_TINY_ROOT, "v1.0-synth-tiny"));
    std::vector<std::string> scenes;
    for (const auto& s : dataset_->tables().scene) scenes.push_back(s.name);
    keyframes_ = new std::vector<contracts::Keyframe>(dataset_->keyframes(scenes));
  }
  static void TearDownTestSuite() {
    delete keyframes_;
    delete dataset_;
  }
  static nuscenes::Dataset* dataset_;
  static std::vector<contracts::Keyframe>* keyframes_;
};
nuscenes::Dataset* TinyPointStats::dataset_ = nullptr;
std::vector<contracts::Keyframe>* TinyPointStats::keyframes_ = nullptr;

TEST_F(TinyPointStats, CountsEqualABruteForceRecountRawAndWithCues) {
  std::size_t boxes = 0, with_points = 0, gained = 0;
  for (std::size_t i = 0; i < keyframes_->size(); i += 3) {
    const contracts::Keyframe& k = (*keyframes_)[i];
    const contracts::Frame f = dataset_->frame(k.keyframe, true);
    const cues::CueSet set = cues::generate_cues(f, masks::load_masks(f, masks::MaskSource{}), cues::CueConfig{});
    const Eigen::Matrix3Xd cue_xyz = set.global_xyz();
    const auto counts = cues::count_box_points(k, f.points.xyz, cue_xyz);
    const auto raw_only = cues::count_box_points(k, f.points.xyz, Eigen::Matrix3Xd(3, 0));
    ASSERT_EQ(counts.size(), k.boxes.size());
    for (std::size_t b = 0; b < k.boxes.size(); ++b) {
      const int raw = brute_force_count(k.boxes[b].box, f.points.xyz);
      EXPECT_EQ(counts[b].raw, raw);
      EXPECT_EQ(counts[b].with_cues, raw + brute_force_count(k.boxes[b].box, cue_xyz));
      EXPECT_EQ(raw_only[b].raw, raw);
      EXPECT_EQ(raw_only[b].with_cues, raw);
      // The generator counted the same scan with the same rule (PROTOCOL section 1).
      EXPECT_EQ(raw, k.boxes[b].num_lidar_pts);
      ++boxes;
      with_points += raw > 0;
      gained += counts[b].with_cues > raw;
    }
  }
  EXPECT_GT(boxes, 50u);
  EXPECT_GT(with_points, 10u);
  EXPECT_GT(gained, 5u);  // so the cue half of the check is not vacuous
}

TEST(PointStats, BinsFollowTheirEdges) {
  EXPECT_EQ(cues::coarse_bin(0), 0);
  EXPECT_EQ(cues::coarse_bin(49), 0);
  EXPECT_EQ(cues::coarse_bin(50), 1);
  EXPECT_EQ(cues::coarse_bin(300), 1);
  EXPECT_EQ(cues::coarse_bin(301), 2);
  EXPECT_EQ(cues::fine_bin(0), 0);
  EXPECT_EQ(cues::fine_bin(1), 1);
  EXPECT_EQ(cues::fine_bin(4), 2);
  EXPECT_EQ(cues::fine_bin(49), 5);
  EXPECT_EQ(cues::fine_bin(50), 6);
  EXPECT_EQ(cues::fine_bin(300), 8);
  EXPECT_EQ(cues::fine_bin(301), 9);
  EXPECT_EQ(cues::fine_bin(1'000'000), 13);
  EXPECT_EQ(cues::fine_bin_name(0), "0");
  EXPECT_EQ(cues::fine_bin_name(2), "2-4");
  EXPECT_EQ(cues::fine_bin_name(8), "200-300");
  EXPECT_EQ(cues::fine_bin_name(13), "5000+");
  EXPECT_THROW(cues::fine_bin_name(14), std::out_of_range);
  // Every fine bin lies inside one coarse bin.
  for (std::size_t b = 0; b + 1 < cues::kFineBinLower.size(); ++b)
    EXPECT_EQ(cues::coarse_bin(cues::kFineBinLower[b]), cues::coarse_bin(cues::kFineBinLower[b + 1] - 1)) << b;
}

TEST(PointStats, HistogramPngDecodes) {
  std::map<std::string, cues::PointHistogram> h;
  for (int p : {0, 3, 3, 60, 400}) h["Car"].add({p, p * 20});  // with cues: 0, 60, 60, 1200, 8000
  h["Pedestrian"].add({7, 70});
  EXPECT_EQ(h["Car"].annotations, 5u);
  EXPECT_EQ(h["Car"].raw, (std::array<std::size_t, 3>{3, 1, 1}));
  EXPECT_EQ(h["Car"].with_cues, (std::array<std::size_t, 3>{1, 2, 2}));
  for (const bool with_cues : {false, true}) {
    const std::string png = cues::render_points_histogram_png(h, with_cues, "test");
    const cv::Mat img = cv::imdecode(cv::Mat(1, static_cast<int>(png.size()), CV_8UC1, const_cast<char*>(png.data())), cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty());
    EXPECT_EQ(img.cols, 1800);  // two panels
  }
}

// Hand-computed: a 2 m wide, 4 m long, 1.5 m high box at the origin, enlarged 1.2x (half
// extents 2.4, 1.2, 0.9), seen from a camera 10 m away along -x.
TEST(AssociationQuality, FitAlongTheRay) {
  const Box box = Box::from_yaw(Eigen::Vector3d::Zero(), Eigen::Vector3d(2.0, 4.0, 1.5), 0.0);
  const Eigen::Vector3d camera(-10, 0, 0);
  auto fit = cues::fit_cue(box, camera, Eigen::Vector3d(1.0, 0.5, 0.2));
  EXPECT_EQ(fit.fit, cues::CueFit::inside);
  fit = cues::fit_cue(box, camera, Eigen::Vector3d(5.0, 0, 0));
  EXPECT_EQ(fit.fit, cues::CueFit::behind);
  EXPECT_NEAR(fit.depth_error_m, 5.0 - 2.4, 1e-12);
  fit = cues::fit_cue(box, camera, Eigen::Vector3d(-6.0, 0, 0));
  EXPECT_EQ(fit.fit, cues::CueFit::in_front);
  EXPECT_NEAR(fit.depth_error_m, 6.0 - 2.4, 1e-12);
  fit = cues::fit_cue(box, camera, Eigen::Vector3d(0, 5.0, 0));  // the ray passes beside the box
  EXPECT_EQ(fit.fit, cues::CueFit::off);
  // A ray that enters through the side: camera at (-10, -10, 0) towards (10, 10, 0) meets the
  // enlarged box between x = y = -1.2 and x = y = 1.2, so a cue at (3, 3, 0) is 1.8 sqrt(2) behind.
  fit = cues::fit_cue(box, Eigen::Vector3d(-10, -10, 0), Eigen::Vector3d(3, 3, 0));
  EXPECT_EQ(fit.fit, cues::CueFit::behind);
  EXPECT_NEAR(fit.depth_error_m, 1.8 * std::sqrt(2.0), 1e-12);
  // The median is the lower median.
  EXPECT_EQ(cues::median_of({3.0, 1.0, 2.0, 10.0}), 2.0);
  EXPECT_EQ(cues::median_of({}), 0.0);
}

// The generator's segmentor writes the annotation each mask shows; oracle masks carry their box's.
TEST_F(TinyPointStats, MasksNameAnnotationsOfTheirOwnKeyframe) {
  std::size_t named = 0, instances = 0, oracle_named = 0, oracle_cues_unknown = 0, oracle_cues = 0, oracle_inside = 0;
  for (std::size_t i = 0; i < keyframes_->size(); i += 2) {
    const contracts::Keyframe& k = (*keyframes_)[i];
    std::set<std::string> tokens;
    for (const auto& b : k.boxes) tokens.insert(b.token.str());
    const contracts::Frame f = dataset_->frame(k.keyframe, true);
    for (const auto& file : masks::load_masks(f, masks::MaskSource{}))
      for (const auto& inst : file.instances) {
        ++instances;
        if (inst.annotation.empty()) continue;
        ++named;
        EXPECT_TRUE(tokens.count(inst.annotation)) << inst.annotation << " is not an annotation of sample " << k.sample_token.str();
      }
    masks::MaskSource oracle;
    oracle.kind = masks::MaskSource::Kind::oracle;
    const auto oracle_files = masks::load_masks(f, oracle, cues::oracle_boxes(*dataset_, k.boxes));
    for (const auto& file : oracle_files)
      for (const auto& inst : file.instances) oracle_named += tokens.count(inst.annotation);
    const cues::CueSet set = cues::generate_cues(f, oracle_files, cues::CueConfig{});
    const cues::CueFits fits = cues::fit_cues(f, k, set);
    ASSERT_EQ(fits.own.size(), set.cues.size());
    for (const auto& fit : fits.own) {
      ++oracle_cues;
      oracle_cues_unknown += fit.fit == cues::CueFit::unknown;
      oracle_inside += fit.fit == cues::CueFit::inside;
    }
  }
  EXPECT_GT(instances, 20u);
  EXPECT_GT(named, instances / 2) << "most of the segmentor's masks show an annotated object";
  EXPECT_GT(oracle_named, 20u);
  EXPECT_GT(oracle_cues, 1000u);
  EXPECT_EQ(oracle_cues_unknown, 0u);  // every oracle mask names its box
  EXPECT_GT(oracle_inside, oracle_cues / 2);
}

}  // namespace

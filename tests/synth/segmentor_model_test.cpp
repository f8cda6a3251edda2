// Simulated segmentor: determinism, threshold, the error model's trends over many seeds, exact
// masks when every noise source is off, merging, false positives, and the preset block parser.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "datasets/synth/segmentor.hpp"
#include "src/core/error.hpp"
#include "tests/support/input_error.hpp"

namespace sot::synth {
namespace {

// A hand-made view: sky everywhere, agents as rectangles, statistics computed from the id image.
struct ViewBuilder {
  RenderedView view;
  explicit ViewBuilder(int w = 320, int h = 180) {
    view.object = cv::Mat1i(h, w, -1);
    view.depth = cv::Mat1f(h, w, 0.0f);
  }
  void wall(cv::Rect r, float depth) { view.depth(r) = depth; }
  void agent(cv::Rect r, int id, float depth) {
    view.object(r) = id;
    view.depth(r) = depth;
  }
  /// unoccluded_scale: unoccluded pixels = visible * scale (> 1 simulates occlusion).
  RenderedView build(int num_objects, double unoccluded_scale = 1.0) {
    view.visible_pixels.assign(num_objects, 0);
    view.unoccluded_pixels.assign(num_objects, 0);
    view.visible_box.assign(num_objects, cv::Rect());
    for (int i = 0; i < num_objects; ++i) {
      cv::Mat1b m(view.object == i);
      view.visible_pixels[i] = cv::countNonZero(m);
      view.unoccluded_pixels[i] = static_cast<std::int64_t>(std::llround(static_cast<double>(view.visible_pixels[i]) * unoccluded_scale));
      std::vector<cv::Point> pts;
      cv::findNonZero(m, pts);
      if (!pts.empty()) view.visible_box[i] = cv::boundingRect(pts);
    }
    return view;
  }
};

/// A view of one agent (id 0) covering `r` at `depth`.
RenderedView one_agent(cv::Rect r, float depth, double unoccluded_scale = 1.0) {
  ViewBuilder vb;
  vb.agent(r, 0, depth);
  return vb.build(1, unoccluded_scale);
}

SegmentorParams noiseless() {
  SegmentorParams p;
  p.miss_base = 0.0;
  p.miss_range_mid_m = 1e4;
  p.miss_size_pixels = 1e-3;
  p.box_jitter = 0.0;
  p.mask_noise = 0.0;
  p.mask_threshold_jitter = 0.0;
  p.boundary_px_max = 0;
  p.false_positives_per_image = 0.0;
  p.merge_probability = 0.0;
  p.score_logit_noise = 0.0;
  return p;
}

bool same(const masks::MaskFile& a, const masks::MaskFile& b) {
  if (a.instances.size() != b.instances.size()) return false;
  for (std::size_t i = 0; i < a.instances.size(); ++i) {
    const auto &x = a.instances[i], &y = b.instances[i];
    if (x.label != y.label || x.score != y.score || x.box_xyxy != y.box_xyxy || x.rle.counts != y.rle.counts) return false;
  }
  return true;
}

RenderedView street(ViewBuilder& vb) {
  vb.wall(cv::Rect(0, 20, 80, 120), 25.0f);    // a building on the left
  vb.wall(cv::Rect(200, 30, 6, 110), 12.0f);   // a pole
  vb.wall(cv::Rect(0, 140, 320, 40), 8.0f);    // road surface (a structure: the view has no ground plane)
  vb.agent(cv::Rect(100, 90, 60, 40), 0, 15.0f);
  vb.agent(cv::Rect(160, 95, 40, 30), 1, 25.0f);  // touches agent 0
  vb.agent(cv::Rect(230, 100, 12, 30), 2, 10.0f);
  vb.agent(cv::Rect(260, 110, 20, 15), 3, 40.0f);
  return vb.build(4, 1.2);
}

const std::vector<ViewObject> kStreetObjects = {{"car", 15.0}, {"car", 25.0}, {"pedestrian", 10.0}, {"traffic_cone", 40.0}};

TEST(Segmentor, SameSeedSameMasksOtherSeedOtherMasks) {
  ViewBuilder vb;
  const RenderedView v = street(vb);
  SegmentorParams p;
  p.false_positives_per_image = 3.0;
  const auto a = simulate_segmentor(v, kStreetObjects, p, 42), b = simulate_segmentor(v, kStreetObjects, p, 42);
  EXPECT_TRUE(same(a, b));
  int differ = 0;
  for (std::uint64_t s = 1; s <= 10; ++s) differ += !same(a, simulate_segmentor(v, kStreetObjects, p, 42 + s));
  EXPECT_EQ(differ, 10);
}

TEST(Segmentor, ThresholdOrderAndMaskSizes) {
  ViewBuilder vb;
  const RenderedView v = street(vb);
  for (double threshold : {0.05, 0.3, 0.7}) {
    SegmentorParams p;
    p.false_positives_per_image = 4.0;
    p.score_threshold = threshold;
    int total = 0;
    for (std::uint64_t s = 0; s < 50; ++s) {
      const auto mf = simulate_segmentor(v, kStreetObjects, p, s);
      EXPECT_EQ(mf.width, 320);
      EXPECT_EQ(mf.height, 180);
      for (std::size_t i = 0; i < mf.instances.size(); ++i) {
        const auto& inst = mf.instances[i];
        EXPECT_GE(inst.score, threshold);
        if (i > 0) {
          EXPECT_LE(inst.score, mf.instances[i - 1].score);
        }
        const cv::Mat1b m = masks::decode(inst.rle);  // throws if the runs do not fill the image
        ASSERT_EQ(m.size(), cv::Size(320, 180));
        const auto& b = inst.box_xyxy;
        const cv::Rect box{cv::Point(static_cast<int>(b[0]), static_cast<int>(b[1])), cv::Point(static_cast<int>(b[2]), static_cast<int>(b[3]))};
        EXPECT_EQ(cv::countNonZero(m), cv::countNonZero(m(box)));  // the mask lies inside its box
        EXPECT_GT(cv::countNonZero(m), 0);
        ++total;
      }
    }
    EXPECT_GT(total, 0) << threshold;
  }
}

TEST(Segmentor, NoiselessMaskOfARectangleIsExact) {
  const RenderedView v = one_agent(cv::Rect(50, 40, 70, 35), 12.0f);
  const auto mf = simulate_segmentor(v, {{"bus", 12.0}}, noiseless(), 3);
  ASSERT_EQ(mf.instances.size(), 1u);
  EXPECT_EQ(mf.instances[0].label, "bus");
  EXPECT_EQ(mf.instances[0].box_xyxy, (std::array<float, 4>{50, 40, 120, 75}));
  const cv::Mat1b m = masks::decode(mf.instances[0].rle);
  EXPECT_EQ(cv::countNonZero(m != (v.object == 0) / 255), 0);
  // Score = logistic(bias + per_log_area * ln(2450 / 2000)) with no occlusion and no noise.
  const SegmentorParams p = noiseless();
  const double logit = p.score_logit_bias + p.score_logit_per_log_area * std::log(2450.0 / 2000.0);
  EXPECT_NEAR(mf.instances[0].score, 1.0 / (1.0 + std::exp(-logit)), 1e-6);
}

TEST(Segmentor, BoundaryNoiseIsModerate) {
  const RenderedView v = one_agent(cv::Rect(60, 50, 90, 60), 12.0f);
  SegmentorParams p;
  p.miss_base = 0.0;
  p.miss_range_mid_m = 1e4;
  p.false_positives_per_image = 0.0;
  double iou_sum = 0.0;
  int n = 0, exact = 0;
  const cv::Mat1b truth((v.object == 0) / 255);
  for (std::uint64_t s = 0; s < 100; ++s) {
    const auto mf = simulate_segmentor(v, {{"car", 12.0}}, p, s);
    ASSERT_EQ(mf.instances.size(), 1u);
    const cv::Mat1b m = masks::decode(mf.instances[0].rle);
    const double inter = cv::countNonZero(m & truth), uni = cv::countNonZero(m | truth);
    iou_sum += inter / uni;
    exact += inter == uni;
    ++n;
  }
  EXPECT_GT(iou_sum / n, 0.85);
  EXPECT_LT(iou_sum / n, 0.99);
  EXPECT_LT(exact, 5);  // noise really changes the masks
}

double detection_rate(const RenderedView& v, const ViewObject& o, const SegmentorParams& p, int seeds) {
  int found = 0;
  for (int s = 0; s < seeds; ++s) found += !simulate_segmentor(v, {o}, p, static_cast<std::uint64_t>(s)).instances.empty();
  return static_cast<double>(found) / seeds;
}

TEST(Segmentor, MissRateRisesWithRange) {
  const RenderedView v = one_agent(cv::Rect(100, 80, 40, 30), 10.0f);
  SegmentorParams p;
  p.false_positives_per_image = 0.0;
  p.score_threshold = 0.0;
  std::vector<double> rates;
  for (double range : {10.0, 40.0, 55.0, 65.0, 80.0}) rates.push_back(detection_rate(v, {"car", range}, p, 600));
  for (std::size_t i = 1; i < rates.size(); ++i) EXPECT_LT(rates[i], rates[i - 1]) << i;
  // Against the model: (1 - miss_base) * (1 - logistic((r - mid) / width)) * (1 - exp(-(1200 - 25) / 60)).
  const double size_term = 1.0 - std::exp(-(1200.0 - 25.0) / 60.0);
  const auto expect = [&](double r) {
    return (1.0 - p.miss_base) * (1.0 - 1.0 / (1.0 + std::exp(-(r - p.miss_range_mid_m) / p.miss_range_width_m))) * size_term;
  };
  const double expect10 = expect(10.0), expect65 = expect(65.0);
  EXPECT_NEAR(rates[0], expect10, 0.03);
  EXPECT_NEAR(rates[3], expect65, 0.06);
}

TEST(Segmentor, MissRateRisesWithOcclusionAndSmallSize) {
  SegmentorParams p;
  p.false_positives_per_image = 0.0;
  p.score_threshold = 0.0;
  std::vector<double> rates;
  for (double scale : {1.0, 1.5, 3.0, 10.0}) {  // visible fraction 1, 0.67, 0.33, 0.1
    rates.push_back(detection_rate(one_agent(cv::Rect(100, 80, 40, 30), 10.0f, scale), {"car", 20.0}, p, 400));
  }
  for (std::size_t i = 1; i < rates.size(); ++i) EXPECT_LT(rates[i], rates[i - 1]) << i;
  ViewBuilder tiny;
  tiny.agent(cv::Rect(100, 80, 6, 4), 0, 10.0f);  // 24 px < min_visible_pixels
  EXPECT_EQ(detection_rate(tiny.build(1), {"car", 20.0}, p, 50), 0.0);
  ViewBuilder small;
  small.agent(cv::Rect(100, 80, 8, 8), 0, 10.0f);
  EXPECT_LT(detection_rate(small.build(1), {"car", 20.0}, p, 400), 0.5);
}

TEST(Segmentor, ScoresGrowWithSizeAndVisibility) {
  SegmentorParams p;
  p.false_positives_per_image = 0.0;
  p.score_threshold = 0.0;
  p.miss_base = 0.0;
  auto mean_score = [&](cv::Rect r, double scale) {
    const RenderedView v = one_agent(r, 10.0f, scale);
    double sum = 0.0;
    int n = 0;
    for (std::uint64_t s = 0; s < 200; ++s)
      for (const auto& inst : simulate_segmentor(v, {{"car", 10.0}}, p, s).instances) sum += inst.score, ++n;
    return n ? sum / n : 0.0;
  };
  const double big = mean_score(cv::Rect(20, 20, 120, 80), 1.0), small = mean_score(cv::Rect(20, 20, 15, 10), 1.0);
  const double occluded = mean_score(cv::Rect(20, 20, 120, 80), 2.0);
  EXPECT_GT(big, small + 0.2);
  EXPECT_GT(big, occluded + 0.05);  // logit 3.25 vs 2.0: about 0.95 vs 0.86
}

TEST(Segmentor, AgentsWithoutAClassAreNeverFound) {
  const RenderedView v = one_agent(cv::Rect(50, 40, 70, 35), 12.0f);
  for (std::uint64_t s = 0; s < 20; ++s) EXPECT_TRUE(simulate_segmentor(v, {{"", 12.0}}, noiseless(), s).instances.empty());
  EXPECT_THROW(simulate_segmentor(v, {}, noiseless(), 0), std::invalid_argument);
}

TEST(Segmentor, TouchingNeighboursOfOneClassMerge) {
  ViewBuilder vb;
  vb.agent(cv::Rect(50, 40, 40, 30), 0, 12.0f);
  vb.agent(cv::Rect(90, 45, 30, 25), 1, 14.0f);  // shares a 25 px border with agent 0
  vb.agent(cv::Rect(200, 40, 30, 30), 2, 14.0f);  // apart
  const RenderedView v = vb.build(3);
  SegmentorParams p = noiseless();
  p.merge_probability = 1.0;
  auto mf = simulate_segmentor(v, {{"car", 12}, {"car", 14}, {"car", 14}}, p, 1);
  ASSERT_EQ(mf.instances.size(), 2u);
  std::vector<std::int64_t> areas = {masks::area(mf.instances[0].rle), masks::area(mf.instances[1].rle)};
  std::sort(areas.begin(), areas.end());
  EXPECT_EQ(areas[0], 900);
  EXPECT_GT(areas[1], 1200 + 750 - 50);  // the union of both (the box fill rounds its notch a little)
  // Other class: no merge. Probability 0: no merge.
  EXPECT_EQ(simulate_segmentor(v, {{"car", 12}, {"truck", 14}, {"car", 14}}, p, 1).instances.size(), 3u);
  p.merge_probability = 0.0;
  EXPECT_EQ(simulate_segmentor(v, {{"car", 12}, {"car", 14}, {"car", 14}}, p, 1).instances.size(), 3u);
  // Merging at 0.3 happens in roughly 30% of seeds.
  p.merge_probability = 0.3;
  int merged = 0;
  for (std::uint64_t s = 0; s < 400; ++s) merged += simulate_segmentor(v, {{"car", 12}, {"car", 14}, {"car", 14}}, p, s).instances.size() == 2;
  EXPECT_NEAR(merged / 400.0, 0.3, 0.07);
}

TEST(Segmentor, FalsePositivesSitOnStructuresWithLowScores) {
  ViewBuilder vb;
  vb.wall(cv::Rect(0, 20, 100, 120), 25.0f);
  vb.wall(cv::Rect(200, 30, 8, 110), 12.0f);
  const RenderedView v = vb.build(0);
  cv::Mat1b structure(v.object.size(), std::uint8_t{0});
  for (int y = 0; y < v.object.rows; ++y)
    for (int x = 0; x < v.object.cols; ++x) structure(y, x) = v.is_static_structure(x, y);
  SegmentorParams p = noiseless();
  p.false_positives_per_image = 3.0;
  p.false_positive_on_structure = 1.0;
  p.score_threshold = 0.0;
  int count = 0;
  double on = 0.0, all = 0.0;
  for (std::uint64_t s = 0; s < 100; ++s)
    for (const auto& inst : simulate_segmentor(v, {}, p, s).instances) {
      ++count;
      EXPECT_LE(inst.score, p.false_positive_score_max + 1e-6);
      EXPECT_NE(std::find(p.false_positive_classes.begin(), p.false_positive_classes.end(), inst.label),
                p.false_positive_classes.end());
      const cv::Mat1b m = masks::decode(inst.rle);
      on += cv::countNonZero(m & structure);
      all += cv::countNonZero(m);
    }
  EXPECT_NEAR(count / 100.0, 3.0, 0.6);  // a few seeds find no room for a blob
  EXPECT_GT(on / all, 0.9);
  // The default threshold removes the faintest ones.
  SegmentorParams q = p;
  q.score_threshold = 0.05;
  int kept = 0;
  for (std::uint64_t s = 0; s < 100; ++s) kept += static_cast<int>(simulate_segmentor(v, {}, q, s).instances.size());
  EXPECT_LT(kept, count);
}

TEST(SegmentorParams, JsonRoundTripAndErrors) {
  const auto& schema = segmentor_schema();
  SegmentorParams p;
  p.miss_base = 0.1;
  p.mask_grid = 14;
  p.false_positive_classes = {"barrier"};
  const SegmentorParams q = schema.read(schema.to_json(p), "s.json");
  EXPECT_EQ(q, p);
  EXPECT_EQ(schema.read(schema.to_json(SegmentorParams{}), "s.json"), SegmentorParams{});
  EXPECT_EQ(schema.read(nlohmann::json::object(), "s.json").score_threshold, 0.05);
  EXPECT_EQ(schema.read(nlohmann::json{{"score_threshold", 0.2}}, "s.json").score_threshold, 0.2);
  auto error = [&](const nlohmann::json& j) { return sot::testing::input_error_of([&] { schema.read(sot::params::Value(j, "s.json", "segmentor")); }); };
  EXPECT_EQ(error({{"miss_bass", 0.1}}), "s.json: segmentor.miss_bass: unknown key 'miss_bass' (did you mean 'miss_base'?)");
  EXPECT_EQ(error({{"miss_base", "high"}}), "s.json: segmentor.miss_base: wrong type: expected a number, got a string");
  EXPECT_EQ(error({{"miss_base", 1.5}}), "s.json: segmentor.miss_base: 1.5 is out of range (must be 0..1)");
  EXPECT_EQ(error({{"mask_grid", 2.5}}), "s.json: segmentor.mask_grid: wrong type: expected an integer, got the number 2.5");
  EXPECT_EQ(error({{"false_positive_classes", {"car", "tree"}}}),
            "s.json: segmentor.false_positive_classes[1]: \"tree\" is not one of: car, truck, trailer, bus, construction_vehicle, "
            "bicycle, motorcycle, pedestrian, traffic_cone, barrier");
  EXPECT_EQ(error({{"false_positive_classes", nlohmann::json::array()}}),
            "s.json: segmentor.false_positive_classes: has 0 elements, expected at least 1");
  EXPECT_EQ(error({{"false_positive_min_px", 50}, {"false_positive_max_px", 20}}),
            "s.json: segmentor.false_positive_min_px: is larger than false_positive_max_px");
  EXPECT_EQ(error(nlohmann::json::array()), "s.json: segmentor: wrong type: expected an object, got an array");
}

}  // namespace
}  // namespace sot::synth

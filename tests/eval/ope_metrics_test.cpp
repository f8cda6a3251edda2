// Success / Precision: thresholds, curves with known areas, pooling = frame-weighted mean.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "eval/ope_metrics.hpp"
#include "eval/paper_reference.hpp"

namespace {

using sot::eval::OpeCounts;

TEST(OpeMetrics, ThresholdsAreNumpyLinspace) {
  const auto& t = sot::eval::overlap_thresholds();
  const auto& d = sot::eval::error_thresholds();
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_EQ(t.back(), 1.0);
  EXPECT_EQ(t[3], 3 * 0.05);  // numpy: i * step, not i / 20
  EXPECT_EQ(d.back(), 2.0);
  EXPECT_EQ(d[10], 1.0);
}

TEST(OpeMetrics, LevelsUseGreaterEqualAndLessEqual) {
  EXPECT_EQ(sot::eval::overlap_level(1.0), 21);
  EXPECT_EQ(sot::eval::overlap_level(0.0), 1);  // overlap 0 passes t = 0
  EXPECT_EQ(sot::eval::overlap_level(0.5), 11);  // 0.5 >= 0.5
  EXPECT_EQ(sot::eval::overlap_level(std::nan("")), 0);
  EXPECT_EQ(sot::eval::error_level(0.0), 21);
  EXPECT_EQ(sot::eval::error_level(1.0), 11);  // 1.0 <= 1.0 .. 2.0
  EXPECT_EQ(sot::eval::error_level(2.0000001), 0);
  EXPECT_EQ(sot::eval::error_level(std::numeric_limits<double>::infinity()), 0);
}

TEST(OpeMetrics, PerfectFramesScoreExactly100) {
  OpeCounts c;
  for (int i = 0; i < 7; ++i) c.add(1.0, 0.0);
  const auto s = sot::eval::finalize(c);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->success, 100.0);
  EXPECT_EQ(s->precision, 100.0);
  EXPECT_FALSE(sot::eval::finalize(OpeCounts{}));
}

TEST(OpeMetrics, CurvesWithKnownArea) {
  // Every frame overlap 0.5: curve 1 on t <= 0.5 (11 points), 0 after: area 0.5 + 0.05 / 2.
  OpeCounts c;
  for (int i = 0; i < 4; ++i) c.add(0.5, 1.0);
  auto s = sot::eval::finalize(c);
  EXPECT_NEAR(s->success, 52.5, 1e-12);
  // Every error 1.0: curve 0 below 1 m, 1 from 1 m (11 points): area (1.0 + 0.05) / 2 x 100.
  EXPECT_NEAR(s->precision, 52.5, 1e-12);
  // Overlaps {1, 0}: curve 1 at t = 0 then 0.5: 0.05 x 0.75 + 19 x 0.05 x 0.5 = 0.5125.
  // Errors {0, inf}: curve 0.5 everywhere: 50.
  OpeCounts d;
  d.add(1.0, 0.0);
  d.add(0.0, std::numeric_limits<double>::infinity());
  s = sot::eval::finalize(d);
  EXPECT_NEAR(s->success, 51.25, 1e-12);
  EXPECT_NEAR(s->precision, 50.0, 1e-12);
  EXPECT_EQ(s->success_curve[0], 1.0);
  EXPECT_EQ(s->success_curve[20], 0.5);
}

TEST(OpeMetrics, CombineIsOrderFree) {
  // Frames at distinct levels, split into three groups: every order of combining the groups gives
  // the counts of adding every frame to one group, histogram bin by bin.
  const std::pair<double, double> frames[] = {{0.32, 0.4}, {0.9, 0.05}, {0.1, 3.0}, {1.0, 0.0}, {0.55, 1.25}, {0.0, 1.9}};
  OpeCounts all, a, b, c;
  for (std::size_t i = 0; i < std::size(frames); ++i) {
    all.add(frames[i].first, frames[i].second);
    (i < 2 ? a : i < 4 ? b : c).add(frames[i].first, frames[i].second);
  }
  for (const OpeCounts& sum : {a + b + c, c + b + a, b + (c + a), (c + a) + b}) {
    EXPECT_EQ(sum.frames, 6);
    EXPECT_EQ(sum.overlap_hist, all.overlap_hist);
    EXPECT_EQ(sum.error_hist, all.error_hist);
  }
  // The bins hold what the frames passed (hand-computed): overlap 0.32 passes 0, 0.05, ..., 0.3 = 7 thresholds.
  EXPECT_EQ(all.overlap_hist[7], 1);
  EXPECT_EQ(all.overlap_hist[21], 1);  // overlap 1.0
  EXPECT_EQ(all.error_hist[0], 1);     // error 3.0 passes none
  EXPECT_EQ(all.error_hist[21], 1);    // error 0.0 passes all
  const auto s = sot::eval::finalize(a + b + c), t = sot::eval::finalize(all);
  EXPECT_EQ(s->success, t->success);
  EXPECT_EQ(s->precision, t->precision);
  EXPECT_GT(s->success, 0.0);
  EXPECT_LT(s->success, 100.0);
}

// A category of n frames whose AUCs are the given values (to 2.5 / n): frames at two adjacent levels.
OpeCounts counts_with_scores(long n, double success, double precision) {
  // A frame passing the first k overlap thresholds has area 0.05k - 0.025 (k = 1..20), 1 for k = 21;
  // one passing the largest k error thresholds has precision (0.1k - 0.05) / 2.
  OpeCounts c;
  c.frames = n;
  auto split = [n](double target, auto& hist) {
    const double per = target / 100.0;         // mean per-frame area (as a fraction)
    const double x = (per + 0.025) / 0.05;     // fractional level
    const int k = static_cast<int>(std::floor(x));
    const long upper = std::lround((x - static_cast<double>(k)) * static_cast<double>(n));  // frames at level k + 1
    hist[k] += n - upper;
    hist[k + 1] += upper;
  };
  split(success, c.overlap_hist);
  split(precision, c.error_hist);
  return c;
}

TEST(OpeMetrics, PooledMeanReproducesThePapersFrameWeightedMean) {
  const auto& paper = sot::eval::paper_tables();
  const sot::eval::PaperRow* m2 = sot::eval::find_paper_row(paper, "M2Track", {});
  ASSERT_NE(m2, nullptr);
  OpeCounts pooled;
  for (const std::string cat : {"Car", "Pedestrian", "Truck", "Trailer", "Bus"}) {
    const auto score = m2->results.at(cat);
    ASSERT_TRUE(score);
    const OpeCounts c = counts_with_scores(paper.table1_frames.at(cat), score->success, score->precision);
    const auto s = sot::eval::finalize(c);
    // Resolution: one frame moving up a level changes the AUC by 5 / n.
    const double tol = 2.5 / static_cast<double>(c.frames) + 1e-9;
    EXPECT_NEAR(s->success, score->success, tol) << cat;
    EXPECT_NEAR(s->precision, score->precision, tol) << cat;
    pooled += c;  // combine
  }
  EXPECT_EQ(pooled.frames, 117278);
  const auto mean = sot::eval::finalize(pooled);
  EXPECT_EQ(std::round(mean->success * 100) / 100, 49.23);
  EXPECT_EQ(std::round(mean->precision * 100) / 100, 62.73);
  EXPECT_NEAR(mean->success, m2->results.at("Mean")->success, 0.005);
  EXPECT_NEAR(mean->precision, m2->results.at("Mean")->precision, 0.005);
}

TEST(OpeMetrics, PaperMeansCheckedAgainstTheirCategories) {
  // M2Track and BAT check out (PROTOCOL section 3); these three do not.
  EXPECT_EQ(sot::eval::paper_mean_inconsistencies(sot::eval::paper_tables()),
            (std::vector<std::string>{"PTT success: Mean 36.33, frame-weighted 36.316",
                                      "GLT-T precision: Mean 54.33, frame-weighted 54.174",
                                      "Baseline (P2P, reimplemented) precision: Mean 71.19, frame-weighted 71.394"}));
}

}  // namespace

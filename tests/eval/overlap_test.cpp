// Hand-computed overlaps, a Monte-Carlo volume oracle and the Boost.Geometry oracle.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "eval/overlap.hpp"
#include "src/core/error.hpp"

namespace {

using sot::Box;
using sot::eval::OverlapMode;

Box box(double x, double y, double z, double w, double l, double h, double yaw = 0.0) {
  return Box::from_yaw({x, y, z}, {w, l, h}, yaw);
}

constexpr OverlapMode kModes[] = {OverlapMode::reference, OverlapMode::centred, OverlapMode::bev};

TEST(Overlap, IdenticalBoxesAreExactlyOne) {
  const Box a = box(1203.7, -877.25, 1.1, 1.9, 4.6, 1.7, 0.7);
  for (auto m : kModes) EXPECT_EQ(sot::eval::overlap(a, a, m), 1.0);
  EXPECT_EQ(sot::eval::center_error(a, a), 0.0);
}

TEST(Overlap, DisjointBoxesAreExactlyZero) {
  const Box a = box(0, 0, 0, 2, 4, 1.5), b = box(10, 0, 0, 2, 4, 1.5);
  const Box touching = box(4, 0, 0, 2, 4, 1.5);  // shares an edge: zero area
  for (auto m : kModes) {
    EXPECT_EQ(sot::eval::overlap(a, b, m), 0.0);
    EXPECT_NEAR(sot::eval::overlap(a, touching, m), 0.0, 1e-12);
  }
  // Same footprint, stacked without vertical overlap.
  EXPECT_EQ(sot::eval::overlap(a, box(0, 0, 3, 2, 4, 1.5), OverlapMode::centred), 0.0);
  EXPECT_EQ(sot::eval::overlap(a, box(0, 0, 3, 2, 4, 1.5), OverlapMode::bev), 1.0);
}

TEST(Overlap, ShiftedByHalfALength) {
  // l = 4 along the heading; shifting by 2 m leaves a 2 x 2 overlap: IoU = 4 / (8 + 8 - 4) = 1/3.
  for (double yaw : {0.0, 0.3, -2.0}) {
    const Box a = box(100, 50, 2, 2, 4, 1.5, yaw);
    const Box b = box(100 + 2 * std::cos(yaw), 50 + 2 * std::sin(yaw), 2, 2, 4, 1.5, yaw);
    for (auto m : kModes) EXPECT_NEAR(sot::eval::overlap(a, b, m), 1.0 / 3.0, 1e-12) << "yaw " << yaw;
    EXPECT_NEAR(sot::eval::center_error(a, b), 2.0, 1e-12);
  }
}

TEST(Overlap, Rotated90Degrees) {
  // A 2 x 4 footprint and the same turned by 90 degrees share a 2 x 2 square: IoU = 4 / 12.
  const Box a = box(0, 0, 0, 2, 4, 1), b = box(0, 0, 0, 2, 4, 1, M_PI / 2);
  for (auto m : kModes) EXPECT_NEAR(sot::eval::overlap(a, b, m), 1.0 / 3.0, 1e-12);
}

TEST(Overlap, Rotated45Degrees) {
  // A 2 x 2 square and the same turned by 45 degrees: a regular octagon of area a^2 (2 sqrt2 - 2).
  const double octagon = 4.0 * (2.0 * std::sqrt(2.0) - 2.0);
  const Box a = box(5, 5, 0, 2, 2, 1), b = box(5, 5, 0, 2, 2, 1, M_PI / 4);
  for (auto m : kModes) EXPECT_NEAR(sot::eval::overlap(a, b, m), octagon / (8.0 - octagon), 1e-12);
  const auto pa = sot::eval::PreparedBox::from(a), pb = sot::eval::PreparedBox::from(b);
  EXPECT_NEAR(sot::eval::bev_intersection_area(pa, pb), octagon, 1e-12);
  EXPECT_NEAR(sot::eval::bev_intersection_area_boost(pa, pb), octagon, 1e-12);
}

TEST(Overlap, DifferentHeightsInEachMode) {
  // Same 2 x 4 footprint (area A = 8). a: cz = 0, h = 2; b: cz = 0.5, h = 1.
  const Box a = box(0, 0, 0, 2, 4, 2), b = box(0, 0, 0.5, 2, 4, 1);
  // reference [cz - h, cz]: [-2, 0] and [-0.5, 0.5] overlap 0.5 -> 0.5A / (2A + A - 0.5A) = 0.2
  EXPECT_NEAR(sot::eval::overlap(a, b, OverlapMode::reference), 0.2, 1e-12);
  // centred: [-1, 1] and [0, 1] overlap 1 -> A / (3A - A) = 0.5
  EXPECT_NEAR(sot::eval::overlap(a, b, OverlapMode::centred), 0.5, 1e-12);
  EXPECT_NEAR(sot::eval::overlap(a, b, OverlapMode::bev), 1.0, 1e-12);
  // Equal heights: the two vertical rules agree. h = 2, cz 0 and 1: overlap 1 of 2 -> 1/3.
  const Box c = box(0, 0, 1, 2, 4, 2);
  EXPECT_NEAR(sot::eval::overlap(a, c, OverlapMode::reference), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(sot::eval::overlap(a, c, OverlapMode::centred), 1.0 / 3.0, 1e-12);
  // BEV error ignores z.
  EXPECT_NEAR(sot::eval::center_error(a, c, sot::eval::ErrorMode::center_bev), 0.0, 1e-15);
  EXPECT_NEAR(sot::eval::center_error(a, c, sot::eval::ErrorMode::center3d), 1.0, 1e-15);
}

Box random_box(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> pos(-2.0, 2.0), size(0.3, 5.0), yaw(-M_PI, M_PI);
  return box(1000 + pos(rng), -500 + pos(rng), pos(rng) * 0.5, size(rng), size(rng), size(rng) * 0.6, yaw(rng));
}

TEST(Overlap, ClippingAgreesWithBoostGeometry) {
  std::mt19937_64 rng(7);
  int intersecting = 0;
  for (int i = 0; i < 20000; ++i) {
    const auto a = sot::eval::PreparedBox::from(random_box(rng)), b = sot::eval::PreparedBox::from(random_box(rng));
    const double fast = sot::eval::bev_intersection_area(a, b), oracle = sot::eval::bev_intersection_area_boost(a, b);
    ASSERT_NEAR(fast, oracle, 1e-9 * (1.0 + oracle)) << "pair " << i;
    intersecting += oracle > 0;
    for (auto m : kModes) ASSERT_NEAR(sot::eval::overlap(a, b, m), sot::eval::overlap_boost(a, b, m), 1e-9);
  }
  EXPECT_GT(intersecting, 5000);  // the test exercises real intersections
}

// Monte-Carlo volume oracle: sample points in a's bounding box, count those inside both boxes.
// `centred` uses the geometric boxes; `reference` the boxes moved down by h/2 ([cz - h, cz]).
double monte_carlo_iou(const Box& a0, const Box& b0, OverlapMode mode, std::mt19937_64& rng, int samples) {
  Box a = a0, b = b0;
  if (mode == OverlapMode::reference) {
    a.center.z() -= a.height() / 2;
    b.center.z() -= b.height() / 2;
  }
  const double r = 0.5 * std::hypot(a.width(), a.length());
  std::uniform_real_distribution<double> ux(-r, r), uz(-0.5 * a.height(), 0.5 * a.height());
  int in_a = 0, in_both = 0;
  for (int i = 0; i < samples; ++i) {
    const Eigen::Vector3d p = a.center + Eigen::Vector3d(ux(rng), ux(rng), uz(rng));
    if (!a.contains(p)) continue;
    ++in_a;
    in_both += b.contains(p);
  }
  const double va = a.width() * a.length() * a.height(), vb = b.width() * b.length() * b.height();
  const double inter = va * in_both / in_a;
  return inter / (va + vb - inter);
}

TEST(Overlap, MatchesMonteCarloVolumeOracle) {
  std::mt19937_64 rng(11);
  for (int i = 0; i < 25; ++i) {
    const Box a = random_box(rng), b = random_box(rng);
    for (auto m : {OverlapMode::reference, OverlapMode::centred}) {
      const double mc = monte_carlo_iou(a, b, m, rng, 400000);
      EXPECT_NEAR(sot::eval::overlap(a, b, m), mc, 0.006) << "pair " << i << " mode " << sot::eval::to_string(m);
    }
  }
}

TEST(Overlap, DegenerateBoxIsAnErrorNamingTheFrame) {
  Box bad = box(0, 0, 0, 0.0, 4, 1.5);
  try {
    sot::eval::check_box(bad, "preds.jsonl", "tracklet abc frame 3", "predicted");
    FAIL() << "no error";
  } catch (const sot::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "preds.jsonl: tracklet abc frame 3: predicted box is degenerate: size [w, l, h] = [0.000000, 4.000000, "
              "1.500000] has a value <= 0");
  }
  bad = box(std::nan(""), 0, 0, 1, 4, 1.5);
  EXPECT_THROW(sot::eval::check_box(bad, "f", "w", "predicted"), sot::InputError);
  EXPECT_NO_THROW(sot::eval::check_box(box(0, 0, 0, 1, 1, 1), "f", "w", "predicted"));
}

TEST(Overlap, ModeNamesRoundTrip) {
  for (auto m : kModes) EXPECT_EQ(sot::eval::parse_overlap_mode(sot::eval::to_string(m)), m);
  EXPECT_THROW(sot::eval::parse_overlap_mode("volume"), std::invalid_argument);
}

}  // namespace

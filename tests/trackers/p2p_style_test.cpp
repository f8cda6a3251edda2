// The `p2p-style` tracker (src/trackers/p2p_style): the bird's-eye correlation on synthetic blobs
// (a known offset found within a cell, a known rotation found by the yaw search), finite boxes on
// empty crops (the motion prior), its parameters, and on the generated tiny dataset: finite and
// deterministic over every Car tracklet, with and without virtual cues, and better than a
// standing-still box on Car Success. With SOTBENCH_MINI_ROOT set (a `generate --preset mini`
// folder), P2PStyleMini prints Success / Precision per category, with the fallback counts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <numbers>
#include <random>
#include <sstream>

#include <tbb/parallel_for.h>

#include "datasets/nuscenes/dataset.hpp"
#include "datasets/nuscenes/frames.hpp"
#include "datasets/nuscenes/tracklets.hpp"
#include "eval/ope_metrics.hpp"
#include "eval/overlap.hpp"
#include "src/core/error.hpp"
#include "src/cues/config.hpp"
#include "src/cues/generator.hpp"
#include "src/masks/mask_source.hpp"
#include "tests/support/tracker_scoring.hpp"
#include "src/trackers/p2p_style/bev_match.hpp"
#include "src/trackers/p2p_style/p2p_style.hpp"
#include "src/trackers/registry.hpp"
#include "tests/support/input_error.hpp"

namespace {

using namespace sot;
using trackers::P2PStyleParams;
using trackers::P2PStyleTracker;

// Points on the visible sides of a car-like box (4.5 x 1.9 x 1.5 m) centred at the origin: an
// L of two faces plus the roof, with a little noise.
Eigen::Matrix3Xf car_blob(std::mt19937& gen, int n = 300) {
  std::uniform_real_distribution<float> u(-1, 1);
  std::normal_distribution<float> noise(0, 0.02f);
  Eigen::Matrix3Xf p(3, n);
  for (int k = 0; k < n; ++k) {
    const int face = k % 3;
    float x = 2.25f * u(gen), y = 0.95f * u(gen), z = 0.75f * u(gen);
    if (face == 0) x = 2.25f;    // front
    if (face == 1) y = -0.95f;   // right side
    if (face == 2) z = 0.75f;    // roof
    p.col(k) << x + noise(gen), y + noise(gen), z + noise(gen);
  }
  return p;
}

Eigen::Matrix3Xf moved(const Eigen::Matrix3Xf& p, double yaw, const Eigen::Vector2d& t) {
  const float c = static_cast<float>(std::cos(yaw)), s = static_cast<float>(std::sin(yaw));
  Eigen::Matrix3Xf out = p;
  for (Eigen::Index k = 0; k < p.cols(); ++k) {
    out(0, k) = c * p(0, k) - s * p(1, k) + static_cast<float>(t.x());
    out(1, k) = s * p(0, k) + c * p(1, k) + static_cast<float>(t.y());
  }
  return out;
}

// Background clutter: a wall along y = 4 and ground-level noise.
Eigen::Matrix3Xf with_clutter(const Eigen::Matrix3Xf& p, std::mt19937& gen) {
  std::uniform_real_distribution<float> u(-4.7f, 4.7f), h(-1.4f, 1.4f);
  const int extra = 200;
  Eigen::Matrix3Xf out(3, p.cols() + extra);
  out.leftCols(p.cols()) = p;
  for (int k = 0; k < extra; ++k) out.col(p.cols() + k) << u(gen), k % 2 ? 4.2f : u(gen), k % 2 ? h(gen) : -1.4f;
  return out;
}

TEST(BevMatch, FindsAKnownOffsetWithinACell) {
  std::mt19937 gen(5);
  const Eigen::Matrix3Xf templ = car_blob(gen);
  const trackers::p2p::SearchExtent extent{4.8, 4.8, -1.5, 1.5};
  for (const char* feature : {"occupancy", "height", "both"}) {
    P2PStyleParams params;
    params.feature = feature;
    params.prior_weight = 0;
    params.stay_margin = 0;
    const auto config = trackers::match_config(params, params.search_region.car);
    for (const Eigen::Vector2d& t : {Eigen::Vector2d(0, 0), Eigen::Vector2d(1.23, -0.57), Eigen::Vector2d(-2.06, 0.31),
                                    Eigen::Vector2d(0.4, 1.9)}) {
      const Eigen::Matrix3Xf search = with_clutter(moved(car_blob(gen), 0.0, t), gen);
      const auto m = trackers::p2p::match_bev(templ, {2.45, 1.15}, search, extent, config);
      ASSERT_TRUE(m.found) << feature;
      EXPECT_LT((m.offset - t).norm(), config.cell_m) << feature << " true " << t.transpose() << " found " << m.offset.transpose();
      EXPECT_GT(m.score, 0.5) << feature;
    }
  }
}

TEST(BevMatch, PriorPicksTheNearerOfTwoEqualTargets) {
  std::mt19937 gen(6);
  const Eigen::Matrix3Xf blob = car_blob(gen);
  Eigen::Matrix3Xf two(3, 2 * blob.cols());
  two << moved(blob, 0, {-1.5, -2.5}), moved(blob, 0, {1.5, 2.5});
  P2PStyleParams params;
  params.prior_weight = 0.05;
  params.stay_margin = 0;
  const auto config = trackers::match_config(params, params.search_region.car);
  const trackers::p2p::SearchExtent extent{4.8, 4.8, -1.5, 1.5};
  EXPECT_LT((trackers::p2p::match_bev(blob, {2.45, 1.15}, two, extent, config, {1.0, 2.0}).offset - Eigen::Vector2d(1.5, 2.5)).norm(), 0.15);
  EXPECT_LT((trackers::p2p::match_bev(blob, {2.45, 1.15}, two, extent, config, {-1.0, -2.0}).offset - Eigen::Vector2d(-1.5, -2.5)).norm(), 0.15);
}

TEST(BevMatch, StaticMarginKeepsStandingStillUnlessThePeakIsClearlyBetter) {
  std::mt19937 gen(9);
  const Eigen::Matrix3Xf blob = car_blob(gen);
  // Two copies of the target: one where it stood (0, 0), one 2 m ahead, equally good matches.
  Eigen::Matrix3Xf two(3, 2 * blob.cols());
  two << moved(blob, 0, {0.0, 0.0}), moved(car_blob(gen), 0, {2.0, 0.0});
  P2PStyleParams params;
  params.prior_weight = 0;
  params.stay_margin = 0;
  const trackers::p2p::SearchExtent extent{4.8, 4.8, -1.5, 1.5};
  const Eigen::Vector2d standing(0.0, 0.0), prior(2.0, 0.0);
  params.static_margin = 0.2;
  const auto with = trackers::p2p::match_bev(blob, {2.45, 1.15}, two, extent, trackers::match_config(params, params.search_region.car),
                                             prior, &standing);
  ASSERT_TRUE(with.found);
  EXPECT_EQ(with.offset, standing);  // no peak beats standing still by 0.2
  // Only the moved copy: standing still scores low, the peak wins.
  const Eigen::Matrix3Xf ahead = moved(car_blob(gen), 0, {2.0, 0.0});
  const auto moves = trackers::p2p::match_bev(blob, {2.45, 1.15}, ahead, extent, trackers::match_config(params, params.search_region.car),
                                              prior, &standing);
  ASSERT_TRUE(moves.found);
  EXPECT_LT((moves.offset - prior).norm(), 0.15);
  // Margin 0: no static decision, the same match as without a standing position.
  params.static_margin = 0;
  params.prior_weight = 0.3;  // the prior's pull picks the copy ahead
  const auto config = trackers::match_config(params, params.search_region.car);
  const auto off = trackers::p2p::match_bev(blob, {2.45, 1.15}, two, extent, config, prior, &standing);
  const auto none = trackers::p2p::match_bev(blob, {2.45, 1.15}, two, extent, config, prior);
  EXPECT_EQ(off.offset, none.offset);
  EXPECT_LT((off.offset - prior).norm(), 0.15);
}

TEST(BevMatch, YawSearchFindsAKnownRotation) {
  std::mt19937 gen(7);
  const Eigen::Matrix3Xf templ = car_blob(gen, 600);
  P2PStyleParams params;
  params.yaw_search = true;
  params.yaw_range_deg = 12;
  params.yaw_steps = 13;  // 2 deg apart
  params.prior_weight = 0;
  params.stay_margin = 0;
  const auto config = trackers::match_config(params, params.search_region.car);
  ASSERT_EQ(config.yaw_offsets.size(), 13u);
  const trackers::p2p::SearchExtent extent{4.8, 4.8, -1.5, 1.5};
  for (const double deg : {-8.0, 0.0, 6.0, 10.0}) {
    const double yaw = deg * std::numbers::pi / 180;
    const Eigen::Matrix3Xf search = moved(car_blob(gen, 600), yaw, {0.8, -0.3});
    const auto m = trackers::p2p::match_bev(templ, {2.45, 1.15}, search, extent, config);
    ASSERT_TRUE(m.found);
    EXPECT_NEAR(m.yaw * 180 / std::numbers::pi, deg, 2.01) << "rotation " << deg;
    EXPECT_LT((m.offset - Eigen::Vector2d(0.8, -0.3)).norm(), 0.2) << "rotation " << deg;
  }
  // Off (the default), the yaw is never changed.
  EXPECT_EQ(trackers::match_config(P2PStyleParams{}, P2PStyleParams{}.search_region.car).yaw_offsets, std::vector<double>{0.0});
}

TEST(BevMatch, EmptyInputsFindNothing) {
  const auto config = trackers::match_config(P2PStyleParams{}, P2PStyleParams{}.search_region.car);
  const trackers::p2p::SearchExtent extent{4.8, 4.8, -1.5, 1.5};
  std::mt19937 gen(8);
  EXPECT_FALSE(trackers::p2p::match_bev(Eigen::Matrix3Xf(3, 0), {2.45, 1.15}, car_blob(gen), extent, config).found);
  EXPECT_FALSE(trackers::p2p::match_bev(car_blob(gen), {2.45, 1.15}, Eigen::Matrix3Xf(3, 0), extent, config).found);
}

contracts::Frame frame_of_points(const Eigen::Matrix3Xd& xyz) {
  contracts::Frame f;
  f.points.xyz = xyz;
  f.source.assign(static_cast<std::size_t>(xyz.cols()), contracts::PointSource::raw);
  return f;
}

Eigen::Matrix3Xd to_global(const Eigen::Matrix3Xf& local, const Box& box) { return box.pose() * local.cast<double>(); }

/// The tracker tests' car: its first box, heading 0.7 rad.
const Box kStart = Box::from_yaw({500.0, 1200.0, 1.0}, {1.9, 4.5, 1.5}, 0.7);

/// A tracker with `params`, initialised on a dense car blob in kStart.
std::unique_ptr<P2PStyleTracker> tracker_on_blob(const P2PStyleParams& params, std::mt19937& gen) {
  auto tracker = std::make_unique<P2PStyleTracker>(params);
  tracker->init(frame_of_points(to_global(car_blob(gen), kStart)), {make_token("t", 1), "Car", make_token("s", 1), kStart});
  return tracker;
}

/// A weak pull towards the motion prior: the defaults (tuned on mostly parked cars) hold back a
/// blob that starts at 1.5 m per frame.
P2PStyleParams weak_prior() {
  P2PStyleParams params;
  params.prior_weight = 0.02;
  params.stay_margin = 0;
  return params;
}

TEST(P2PStyleTracker, FollowsAMovingBlobAndFallsBackOnEmptyFrames) {
  std::mt19937 gen(9);
  P2PStyleParams params = weak_prior();
  params.motion_damping = 0.5;
  const auto tracker = tracker_on_blob(params, gen);
  // 1.5 m per frame along the heading, two empty frames, then the blob again.
  Box truth = kStart, reference = kStart;
  for (int k = 1; k <= 8; ++k) {
    truth.center += 1.5 * Eigen::Vector3d(std::cos(0.7), std::sin(0.7), 0);
    const bool empty = k == 5 || k == 6;
    const auto out = tracker->track(frame_of_points(empty ? Eigen::Matrix3Xd(3, 0) : to_global(car_blob(gen), truth)), reference);
    ASSERT_TRUE(out.box.center.allFinite()) << "frame " << k;
    EXPECT_NEAR(out.box.yaw(), 0.7, 1e-12) << "yaw is kept";
    if (k <= 4) {
      EXPECT_FALSE(out.fallback) << "frame " << k;
      EXPECT_LT((out.box.center - truth.center).head<2>().norm(), 0.2) << "frame " << k;
    }
    if (empty) {
      // The motion prior: the last step, damped by 0.5 per frame, along the heading.
      EXPECT_TRUE(out.fallback) << "frame " << k;
      const Eigen::Vector3d step = out.box.center - reference.center;
      EXPECT_NEAR(step.head<2>().norm(), 1.5 * std::pow(0.5, k - 4), 0.2) << "frame " << k;
      EXPECT_NEAR(std::atan2(step.y(), step.x()), 0.7, 0.1) << "frame " << k;
    }
    reference = out.box;
  }
}

TEST(P2PStyleTracker, APeakOverAFewStrayPointsIsNotAMotion) {
  // A parked car fades (occluded): frame 1 holds 30 points shaped like a piece of it 2 m to its side,
  // beside a wall. The template still correlates there, but the moved box holds fewer than
  // min_points of frame 1, so the box keeps the motion prior (standing still) instead of jumping,
  // and it keeps standing on the next empty frames. With the car's 300 points at that place the
  // same correlation moves the box: the rule is about the evidence, not the correlation.
  const Box& start = kStart;
  for (const int n : {30, 300}) {
    std::mt19937 gen(4);
    const auto tracker = tracker_on_blob(P2PStyleParams{}, gen);
    const Eigen::Matrix3Xf piece = moved(car_blob(gen, n), 0.0, {0.0, 2.0});
    const auto out = tracker->track(frame_of_points(to_global(with_clutter(piece, gen), start)), start);
    const double moved_m = (out.box.center - start.center).head<2>().norm();
    if (n == 30) {
      EXPECT_TRUE(out.fallback);
      EXPECT_EQ(moved_m, 0.0);
      const auto next = tracker->track(frame_of_points(Eigen::Matrix3Xd(3, 0)), out.box);
      EXPECT_EQ((next.box.center - start.center).head<2>().norm(), 0.0) << "no jump to repeat";
    } else {
      EXPECT_FALSE(out.fallback);
      EXPECT_NEAR(moved_m, 2.0, 0.2);
    }
  }
}

TEST(P2PStyleTracker, ASettledBoxDoesNotFollowAPassingCar) {
  // A parked car holds still for four frames; in the fifth it is hidden and another car passes
  // in the next lane, 3 m to its side. The template correlates on the passing car and its box holds the points,
  // so only the start gate (a settled box's first step is at most start_max_m) keeps the box on
  // the parked car; with the gate off the box jumps onto the passing car.
  const Box& start = kStart;
  for (const int settle : {3, 0}) {
    std::mt19937 gen(6);
    P2PStyleParams params;
    params.settle_frames = settle;
    const auto tracker = tracker_on_blob(params, gen);
    Box reference = start;
    for (int k = 1; k <= 4; ++k) {
      reference = tracker->track(frame_of_points(to_global(car_blob(gen), start)), reference).box;
      ASSERT_LT((reference.center - start.center).head<2>().norm(), trackers::StartGate::kStillM) << "frame " << k;
    }
    const Eigen::Matrix3Xf passing = moved(car_blob(gen), 0.0, {0.0, 3.0});
    const auto out = tracker->track(frame_of_points(to_global(passing, start)), reference);
    const double moved_m = (out.box.center - start.center).head<2>().norm();
    if (settle > 0) {
      EXPECT_TRUE(out.fallback);
      EXPECT_EQ(moved_m, 0.0);
    } else {
      EXPECT_FALSE(out.fallback);
      EXPECT_NEAR(moved_m, 3.0, 0.2);
    }
  }
}

TEST(P2PStyleTracker, ASparseTargetThatSlowsDownPullsItsBoxBack) {
  // A car at 1.5 m per frame, dense for three frames; then it slows to 1.2 m per frame and holds
  // only 40 points (too few to correlate), so the motion prior runs 0.3 m further ahead of it each
  // frame. The re-centring shifts each moved box back by the least that keeps the car's points
  // inside it: here it takes back about half of the run-away, frame after frame; with it off the
  // box runs away at the full 0.3 m per frame.
  const Eigen::Vector3d heading(std::cos(0.7), std::sin(0.7), 0);
  double ahead[2] = {0, 0};  // after the last frame, along the heading [m]: re-centred, prior alone
  for (const int refine : {20, 0}) {
    std::mt19937 gen(11);
    P2PStyleParams params = weak_prior();
    params.refine_min_points = refine;
    const auto tracker = tracker_on_blob(params, gen);
    Box truth = kStart, reference = kStart;
    for (int k = 1; k <= 12; ++k) {
      const bool sparse = k > 3;
      truth.center += (sparse ? 1.2 : 1.5) * heading;
      const auto out = tracker->track(frame_of_points(to_global(car_blob(gen, sparse ? 40 : 300), truth)), reference);
      if (sparse) {
        EXPECT_TRUE(out.fallback) << "frame " << k << ": too few points to correlate";
      }
      reference = out.box;
    }
    ahead[refine > 0 ? 0 : 1] = (reference.center - truth.center).dot(heading);
  }
  EXPECT_GT(ahead[1], 2.5) << "the motion prior alone: 9 frames x 0.3 m";
  EXPECT_LT(ahead[0], 0.7 * ahead[1]) << "re-centred";
  EXPECT_GT(ahead[0], 0.0) << "the least shift that covers the points: still ahead";
}

TEST(P2PStyleTracker, UnknownCategoryIsATrackerError) {
  P2PStyleTracker tracker(P2PStyleParams{});
  EXPECT_THROW(tracker.init(frame_of_points(Eigen::Matrix3Xd(3, 0)), {make_token("t", 1), "Tram", make_token("s", 1), Box{}}),
               trackers::TrackerError);
}

TEST(P2PStyleParams, ReadWithTheSchemaAndRegistered) {
  const auto& schema = trackers::p2p_style_params_schema();
  const P2PStyleParams d{};
  EXPECT_EQ(schema.to_json(schema.read(schema.to_json(d), "p.json")), schema.to_json(d));
  const auto fails = [&](const char* text, const std::string& part) {
    const std::string error = sot::testing::input_error_of([&] { schema.read(nlohmann::json::parse(text), "p.json"); });
    EXPECT_NE(error.find(part), std::string::npos) << text << ": " << error;
  };
  fails(R"({"min_scor": 0.1})", "did you mean 'min_score'");
  fails(R"({"yaw_steps": 4})", "must be odd");
  fails(R"({"feature": "colour"})", "feature");
  fails(R"({"search_region": {"Car": {"cell_m": 2}}})", "search_region.Car.cell_m");
  fails(R"({"search_region": {"Car": {"half_extent_m": [4.8, 4.8]}}})", "half_extent_m");
  fails(R"({"search_region": {"Tram": {}}})", "Tram");
  fails(R"({"search_region": {"Pedestrian": {"min_points": -1}}})", "search_region.Pedestrian.min_points");
  fails(R"({"settle_frames": -1})", "settle_frames");
  fails(R"({"start_max_m": "far"})", "start_max_m");
  EXPECT_EQ(schema.read(nlohmann::json::parse(R"({"search_region": {"Bus": {"min_points": 7}}})"), "p.json").search_region.bus.min_points, 7);
  EXPECT_EQ(d.search_region.pedestrian.min_points, 10);
  EXPECT_EQ(d.search_region.car.min_points, 0) << "Car takes the tracker's min_points";
  trackers::register_builtin_trackers();
  const auto& spec = trackers::registry().at("p2p-style");
  EXPECT_TRUE(spec.uses_points);
  EXPECT_EQ(spec.describe()["search_region"]["Pedestrian"]["half_extent_m"]["default"], nlohmann::ordered_json({1.92, 1.92, 1.5}));
  EXPECT_NE(spec.make(nlohmann::json::object(), ""), nullptr);
}

// ---- On a generated dataset --------------------------------------------------------------------

struct Scores {
  eval::OpeCounts tracker, standing_still;
  std::vector<std::vector<Box>> boxes;  ///< per tracklet, per frame
  long fallbacks = 0;
};

/// Runs p2p-style over the tracklets (in parallel; each tracklet's result lands in its own slot)
/// and scores it and the standing-still box (the first box on every frame) with the OPE functions.
Scores run_and_score(const nuscenes::Dataset& d, const std::vector<contracts::Tracklet>& tracklets,
                     const P2PStyleParams& params, bool with_cues) {
  sot::testing::StepOptions options;
  if (with_cues) options.cues = cues::CueConfig{};
  std::vector<runner::TrackletResult> results(tracklets.size());
  tbb::parallel_for(std::size_t{0}, tracklets.size(), [&](std::size_t i) {
    P2PStyleTracker tracker(params);
    results[i] = sot::testing::track_tracklet(d, tracklets[i], tracker, options);
  });
  Scores s;
  for (std::size_t i = 0; i < tracklets.size(); ++i) {
    const auto& t = tracklets[i];
    const eval::GtTracklet floor_of = eval::gt_tracklet_of(t);  // the reports' first-box floor (eval/floors.hpp)
    s.boxes.emplace_back();
    for (std::size_t k = 0; k < t.frames.size(); ++k) {
      const Box& box = results[i].frames[k].output.box;
      s.boxes.back().push_back(box);
      s.fallbacks += results[i].frames[k].output.fallback ? 1 : 0;
      const Box& gt = t.frames[k].gt_box;
      if (k == 0) {
        s.tracker.add(1.0, 0.0);  // the protocol's first frame
        s.standing_still.add(1.0, 0.0);
        continue;
      }
      s.tracker.add(eval::overlap(box, gt), eval::center_error(box, gt));
      const Box still = eval::floor_box(eval::FloorKind::first_box, floor_of, k);
      s.standing_still.add(eval::overlap(still, gt), eval::center_error(still, gt));
    }
  }
  return s;
}

class P2PStyleTiny : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dataset_ = new nuscenes::Dataset(nuscenes::Dataset::open(SOTBENCH_TINY_ROOT, "v1.0-synth-tiny"));
    cars_ = new std::vector<contracts::Tracklet>(nuscenes::build_tracklets(*dataset_, {}, {"Car"}).tracklets);
  }
  static void TearDownTestSuite() {
    delete cars_;
    delete dataset_;
  }
  static inline nuscenes::Dataset* dataset_ = nullptr;
  static inline std::vector<contracts::Tracklet>* cars_ = nullptr;
};

TEST_F(P2PStyleTiny, FiniteDeterministicAndBeatsStandingStillOnCar) {
  ASSERT_GE(cars_->size(), 5u);
  for (const bool with_cues : {false, true}) {
    const Scores a = run_and_score(*dataset_, *cars_, P2PStyleParams{}, with_cues);
    const Scores b = run_and_score(*dataset_, *cars_, P2PStyleParams{}, with_cues);
    for (const auto& tracklet : a.boxes)
      for (const Box& box : tracklet) ASSERT_TRUE(box.is_valid());
    ASSERT_EQ(a.boxes.size(), b.boxes.size());
    for (std::size_t i = 0; i < a.boxes.size(); ++i)
      for (std::size_t k = 0; k < a.boxes[i].size(); ++k) {
        ASSERT_EQ(a.boxes[i][k].center, b.boxes[i][k].center) << "tracklet " << i << " frame " << k;
        ASSERT_EQ(a.boxes[i][k].orientation.coeffs(), b.boxes[i][k].orientation.coeffs());
      }
    const auto tracker = eval::finalize(a.tracker), still = eval::finalize(a.standing_still);
    ASSERT_TRUE(tracker && still);
    std::cout << "tiny Car " << (with_cues ? "with" : "without") << " cues: p2p-style " << tracker->success << " / "
              << tracker->precision << ", standing still " << still->success << " / " << still->precision << ", "
              << a.fallbacks << " fallbacks in " << tracker->frames << " frames\n";
    if (!with_cues) {
      // The README's figures on mini say where cues stand (they do not help it there).
      EXPECT_GT(tracker->success, still->success);
      EXPECT_GT(tracker->precision, still->precision);
    }
  }
}

// cue_share: 0 gives exactly the boxes of frames without cues, 1 those of every cue (the default),
// a share between them other boxes, the same on every run.
TEST_F(P2PStyleTiny, CueShareSelectsTheCuesUsed) {
  const auto same = [](const Scores& a, const Scores& b) {
    if (a.boxes.size() != b.boxes.size()) return false;
    for (std::size_t i = 0; i < a.boxes.size(); ++i)
      for (std::size_t k = 0; k < a.boxes[i].size(); ++k)
        if (a.boxes[i][k].center != b.boxes[i][k].center) return false;
    return true;
  };
  P2PStyleParams none, half, all;
  none.cue_share = 0.0;
  half.cue_share = 0.5;
  all.cue_share = 1.0;
  const Scores raw = run_and_score(*dataset_, *cars_, P2PStyleParams{}, false);
  const Scores with_all = run_and_score(*dataset_, *cars_, P2PStyleParams{}, true);
  EXPECT_TRUE(same(run_and_score(*dataset_, *cars_, none, true), raw));
  EXPECT_TRUE(same(run_and_score(*dataset_, *cars_, all, true), with_all));
  ASSERT_FALSE(same(raw, with_all));  // the cues change this data's boxes at all
  const Scores a = run_and_score(*dataset_, *cars_, half, true), b = run_and_score(*dataset_, *cars_, half, true);
  EXPECT_TRUE(same(a, b));
  EXPECT_FALSE(same(a, with_all));
  EXPECT_FALSE(same(a, raw));
}

TEST_F(P2PStyleTiny, EmptyCropsGiveFiniteBoxes) {
  // A search region far smaller than any step of a moving car empties the crops on many frames.
  P2PStyleParams params;
  params.search_region.car = {{0.3, 0.3, 0.2}, 0.05};
  const Scores s = run_and_score(*dataset_, *cars_, params, false);
  for (const auto& tracklet : s.boxes)
    for (const Box& box : tracklet) ASSERT_TRUE(box.is_valid());
  EXPECT_GT(s.fallbacks, 0);
}

// The README's numbers: every category of a mini dataset (SOTBENCH_MINI_ROOT; version
// SOTBENCH_MINI_VERSION, default v1.0-synth-mini), without and with cues (mask files, default cue
// config); SOTBENCH_P2P_PARAMS may hold a JSON object of parameters (how they were tuned).
TEST(P2PStyleMini, SuccessPrecisionPerCategory) {
  const char* root = std::getenv("SOTBENCH_MINI_ROOT");
  if (!root) GTEST_SKIP() << "set SOTBENCH_MINI_ROOT to a generated mini dataset";
  const char* version = std::getenv("SOTBENCH_MINI_VERSION");
  const char* json = std::getenv("SOTBENCH_P2P_PARAMS");
  const P2PStyleParams params =
      trackers::p2p_style_params_schema().read(json ? nlohmann::json::parse(json) : nlohmann::json::object(), "SOTBENCH_P2P_PARAMS");
  // Optional: SOTBENCH_MINI_CATEGORIES=Car,Pedestrian (default all), SOTBENCH_MINI_CUES=0 (no cue runs).
  const char* only = std::getenv("SOTBENCH_MINI_CATEGORIES");
  const char* cues_env = std::getenv("SOTBENCH_MINI_CUES");
  const bool run_cues = !cues_env || std::string(cues_env) != "0";
  std::vector<std::string> categories;
  for (std::stringstream list(only ? only : ""); list.good();) {
    std::string c;
    std::getline(list, c, ',');
    if (!c.empty()) categories.push_back(c);
  }
  const auto d = nuscenes::Dataset::open(root, version ? version : "v1.0-synth-mini");
  const auto set = nuscenes::build_tracklets(d, {}, categories);
  std::map<std::string, std::vector<contracts::Tracklet>> by_category;
  for (const auto& t : set.tracklets) by_category[t.category].push_back(t);
  std::ostringstream table;
  table << "| category | tracklets / frames | standing still | p2p-style | p2p-style + cues | fallbacks (no cues / cues) |\n"
        << "|---|---|---|---|---|---|\n";
  const auto cell = [](const eval::OpeCounts& c) {
    const auto s = eval::finalize(c);
    std::ostringstream o;
    o.setf(std::ios::fixed);
    o.precision(1);
    o << s->success << " / " << s->precision;
    return o.str();
  };
  for (const std::string& category : set.fingerprint.category_order) {
    const auto it = by_category.find(category);
    if (it == by_category.end()) continue;
    const Scores raw = run_and_score(d, it->second, params, false);
    const Scores cued = run_cues ? run_and_score(d, it->second, params, true) : raw;
    std::ostringstream row;
    row << "| " << category << " | " << it->second.size() << " / " << raw.tracker.frames << " | " << cell(raw.standing_still)
        << " | " << cell(raw.tracker) << " | " << cell(cued.tracker) << " | " << raw.fallbacks << " / " << cued.fallbacks << " |\n";
    table << row.str();
    std::cout << row.str() << std::flush;
    if (category == "Car") {
      EXPECT_GT(eval::finalize(raw.tracker)->success, eval::finalize(raw.standing_still)->success);
      if (run_cues) {
        EXPECT_GT(eval::finalize(cued.tracker)->success, eval::finalize(raw.standing_still)->success);
      }
    }
  }
  std::cout << "\n" << table.str();
}

}  // namespace

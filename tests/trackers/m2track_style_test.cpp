// `m2track-style` (src/trackers/m2track_style): the voxel index against brute force, the
// registration on a synthetic object with a known motion and outliers, the static decision, empty
// crops, determinism, the parameters, and Car Success above standing still on the tiny dataset.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "src/core/error.hpp"
#include "src/trackers/m2track_style/m2track_style.hpp"
#include "src/trackers/m2track_style/registration.hpp"
#include "src/trackers/m2track_style/voxel_index.hpp"
#include "src/trackers/registry.hpp"
#include "tests/support/tracker_scoring.hpp"

namespace {

using namespace sot;
using namespace sot::trackers;
using namespace sot::trackers::m2track;

TEST(M2TrackVoxelIndex, MatchesBruteForceWithTies) {
  std::mt19937 gen(5);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = trial * 17;
    // Coordinates on a 0.1 m lattice: equal distances are common.
    std::uniform_int_distribution<int> coord(-20, 20);
    Eigen::Matrix3Xd pts(3, n);
    for (int i = 0; i < n; ++i) pts.col(i) = Eigen::Vector3d(coord(gen), coord(gen), coord(gen) / 4) * 0.1;
    const double radius = 0.05 + 0.04 * (trial % 10);
    const VoxelIndex index(pts, 0.03 + 0.05 * (trial % 7));
    std::uniform_int_distribution<int> query(-25, 25);
    for (int q = 0; q < 200; ++q) {
      // On the lattice, beside it, and far outside the points.
      const double far = q % 50 == 0 ? 10.0 : 0.0;
      const Eigen::Vector3d p = Eigen::Vector3d(query(gen) + far, query(gen), query(gen) / 4) * 0.1 + Eigen::Vector3d(0.01 * (q % 3), 0, 0);
      const Neighbour got = index.nearest(p, radius), want = brute_force_nearest(pts, p, radius);
      ASSERT_EQ(got.index, want.index) << "trial " << trial << " query " << q;
      if (want.index >= 0) {
        ASSERT_DOUBLE_EQ(got.squared_distance, want.squared_distance);
      }
    }
  }
}

// A car-like object's surface points: two visible faces of a 4.4 x 1.8 x 1.5 m block.
Eigen::Matrix3Xd car_surface(std::mt19937& gen, int n) {
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::Matrix3Xd pts(3, n);
  for (int i = 0; i < n; ++i) {
    const double z = -0.4 + 1.4 * u(gen);
    if (i % 2 == 0) pts.col(i) = Eigen::Vector3d(-2.2 + 4.4 * u(gen), -0.9, z);  // side
    else pts.col(i) = Eigen::Vector3d(2.2, -0.9 + 1.8 * u(gen), z);               // front
  }
  return pts;
}

TEST(M2TrackRegistration, RecoversAKnownMotionWithOutliers) {
  std::mt19937 gen(11);
  const Eigen::Matrix3Xd source = car_surface(gen, 300);
  const Motion truth{Eigen::Vector3d(0.7, -0.35, 0.05), 0.08};
  std::normal_distribution<double> noise(0, 0.02);
  std::uniform_real_distribution<double> anywhere(-4, 4);
  // Frame t: a fresh sampling of the moved surface, 30% outliers (clutter) around it.
  const Eigen::Matrix3Xd fresh = car_surface(gen, 300);
  Eigen::Matrix3Xd target(3, 430);
  for (int i = 0; i < 300; ++i) target.col(i) = truth.apply(fresh.col(i)) + Eigen::Vector3d(noise(gen), noise(gen), noise(gen));
  for (int i = 300; i < 430; ++i) target.col(i) = Eigen::Vector3d(anywhere(gen), anywhere(gen), anywhere(gen) / 4);
  const RegistrationSettings settings;
  const VoxelIndex index(target, settings.max_distance / 2);
  // Started from a prior 0.4 m and 3 degrees off.
  const Motion prior{Eigen::Vector3d(0.4, -0.1, 0.0), 0.03};
  const RegistrationResult r = register_points(source, target, index, prior, settings);
  EXPECT_NEAR(r.motion.t.x(), truth.t.x(), 0.08);
  EXPECT_NEAR(r.motion.t.y(), truth.t.y(), 0.08);
  EXPECT_NEAR(r.motion.t.z(), truth.t.z(), 0.08);
  EXPECT_NEAR(r.motion.yaw, truth.yaw, 0.02);
  EXPECT_GT(r.inliers, 200);
  // The fitted motion fits far better than no motion.
  EXPECT_LT(r.mean_cost + 0.2, score_motion(source, index, {}, settings).mean_cost);
}

// A synthetic frame: the given global points, nothing else.
contracts::Frame frame_of(const Eigen::Matrix3Xd& global) {
  contracts::Frame f;
  f.points.xyz = global;
  f.source.assign(static_cast<std::size_t>(global.cols()), contracts::PointSource::raw);
  return f;
}

contracts::FirstBox first_box_at(const Eigen::Vector3d& c, double yaw) {
  contracts::FirstBox b;
  b.category = "Car";
  b.box = Box::from_yaw(c, Eigen::Vector3d(1.8, 4.4, 1.5), yaw);
  return b;
}

// The car's surface points placed in the global frame at a box pose, plus a ground plane.
Eigen::Matrix3Xd scene_with_car(std::mt19937& gen, const Box& box) {
  const Eigen::Matrix3Xd car = car_surface(gen, 200);
  std::uniform_real_distribution<double> g(-8, 8);
  Eigen::Matrix3Xd out(3, 400);
  for (int i = 0; i < 200; ++i) out.col(i) = box.center + box.orientation * car.col(i);
  for (int i = 200; i < 400; ++i) out.col(i) = Eigen::Vector3d(box.center.x() + g(gen), box.center.y() + g(gen), box.center.z() - 0.75);
  return out;
}

TEST(M2TrackStyle, StaticObjectGivesTheStaticDecision) {
  std::mt19937 gen(3);
  const contracts::FirstBox first = first_box_at({100, 50, 0.75}, 0.6);
  M2TrackStyleTracker tracker(M2TrackParams{});
  tracker.init(frame_of(scene_with_car(gen, first.box)), first);
  Box reference = first.box;
  for (int t = 0; t < 4; ++t) {
    const TrackOutput out = tracker.track(frame_of(scene_with_car(gen, first.box)), reference);
    EXPECT_EQ(tracker.last_state(), M2TrackState::static_target) << "frame " << t;
    EXPECT_FALSE(out.fallback);
    EXPECT_EQ(out.box.center, first.box.center);
    reference = out.box;
  }
}

TEST(M2TrackStyle, MovingObjectIsFollowed) {
  std::mt19937 gen(4);
  const contracts::FirstBox first = first_box_at({100, 50, 0.75}, 0.6);
  M2TrackStyleTracker tracker(M2TrackParams{});
  tracker.init(frame_of(scene_with_car(gen, first.box)), first);
  Box reference = first.box, truth = first.box;
  const Eigen::Vector3d step = first.box.orientation * Eigen::Vector3d(0.8, 0, 0);  // 1.6 m/s forward
  for (int t = 0; t < 5; ++t) {
    truth.center += step;
    const TrackOutput out = tracker.track(frame_of(scene_with_car(gen, truth)), reference);
    EXPECT_EQ(tracker.last_state(), M2TrackState::moving) << "frame " << t;
    EXPECT_LT((out.box.center - truth.center).norm(), 0.15) << "frame " << t;
    reference = out.box;
  }
}

TEST(M2TrackStyle, ASettledBoxRefusesAnImplausibleStart) {
  // Four frames standing still, then the points 1.5 m ahead in one frame (from rest that is
  // 12 m/s^2): the start gate holds the box; with the gate off the registration follows.
  for (const int settle : {3, 0}) {
    std::mt19937 gen(5);
    const contracts::FirstBox first = first_box_at({100, 50, 0.75}, 0.6);
    M2TrackParams params;
    params.settle_frames = settle;
    M2TrackStyleTracker tracker(params);
    tracker.init(frame_of(scene_with_car(gen, first.box)), first);
    Box reference = first.box;
    for (int t = 0; t < 4; ++t) reference = tracker.track(frame_of(scene_with_car(gen, first.box)), reference).box;
    ASSERT_EQ(reference.center, first.box.center);
    Box jumped = first.box;
    jumped.center += first.box.orientation * Eigen::Vector3d(1.5, 0, 0);
    const TrackOutput out = tracker.track(frame_of(scene_with_car(gen, jumped)), reference);
    if (settle > 0) {
      EXPECT_TRUE(out.fallback);
      EXPECT_EQ(out.box.center, first.box.center);
    } else {
      EXPECT_EQ(tracker.last_state(), M2TrackState::moving);
      EXPECT_LT((out.box.center - jumped.center).norm(), 0.2);
    }
  }
}

TEST(M2TrackStyle, EmptyAndTinyCropsGiveFiniteBoxesFromTheMotionPrior) {
  const contracts::FirstBox first = first_box_at({10, -5, 0.75}, -2.0);
  for (const int n : {0, 1, 5}) {
    M2TrackStyleTracker tracker(M2TrackParams{});
    Eigen::Matrix3Xd few(3, n);
    for (int i = 0; i < n; ++i) few.col(i) = first.box.center + Eigen::Vector3d(0.1 * i, 0, 0);
    tracker.init(frame_of(few), first);
    Box reference = first.box;
    // The runner's reference boxes move 0.5 m per frame: the prior continues them, damped.
    for (int t = 0; t < 4; ++t) {
      const TrackOutput out = tracker.track(frame_of(Eigen::Matrix3Xd(3, 0)), reference);
      EXPECT_TRUE(out.fallback);
      EXPECT_EQ(tracker.last_state(), M2TrackState::fallback);
      EXPECT_TRUE(out.box.is_valid());
      reference = out.box;
      reference.center.x() += 0.5;
    }
  }
}

TEST(M2TrackStyle, ParametersAreReadByTheOneReaderAndRegistered) {
  register_builtin_trackers();
  const TrackerSpec& spec = registry().at("m2track-style");
  const nlohmann::json defaults = spec.normalise(nlohmann::json::object(), "cfg.json");
  EXPECT_EQ(defaults.at("region_scale"), 1.25);
  EXPECT_EQ(defaults.at("region_offset_m"), 2.0);
  EXPECT_EQ(spec.normalise(defaults, "cfg.json"), defaults);
  EXPECT_THROW(spec.normalise({{"iteratons", 3}}, "cfg.json"), InputError);
  EXPECT_THROW(spec.normalise({{"iterations", "many"}}, "cfg.json"), InputError);
  EXPECT_THROW(spec.normalise({{"min_distance_m", 2.0}, {"max_distance_m", 1.0}}, "cfg.json"), InputError);
  EXPECT_TRUE(spec.describe().contains("prior_damping"));
  EXPECT_NE(spec.make(nlohmann::json::object(), "cfg.json"), nullptr);
}

// The tiny generated dataset (tests/CMakeLists.txt fixture), Car tracklets.
class M2TrackTiny : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dataset_ = std::make_unique<nuscenes::Dataset>(nuscenes::Dataset::open(SOTBENCH_TINY_ROOT, "v1.0-synth-tiny"));
    cars_ = sot::testing::tracklets_of(*dataset_, "Car");
  }
  static void TearDownTestSuite() { dataset_.reset(); }
  static sot::testing::ScoredRun run(const sot::testing::StepOptions& options = {}) {
    return sot::testing::run_tracker(*dataset_, cars_, [] { return std::make_unique<M2TrackStyleTracker>(M2TrackParams{}); }, options);
  }
  static inline std::unique_ptr<nuscenes::Dataset> dataset_;
  static inline std::vector<contracts::Tracklet> cars_;
};

// The default configuration, raw points (the protocol's input). On this dataset most cars are
// parked and annotated with jitter, so standing still is a strong floor (tiny seed 3: 78.1 / 79.3).
TEST_F(M2TrackTiny, BeatsStandingStillOnCar) {
  ASSERT_GE(cars_.size(), 10u);
  const auto still = eval::finalize(sot::testing::standing_still(cars_));
  const auto s = eval::finalize(run().counts);
  ASSERT_TRUE(s && still);
  EXPECT_GT(s->success, still->success);
  EXPECT_GT(s->precision, still->precision);
}

// With virtual cues on the frames: finite, deterministic; cues "never" gives exactly the boxes of
// the raw frames (the tracker tells cues from raw points by Frame::source), the default uses them.
TEST_F(M2TrackTiny, CuesAreUsedOnlyAsConfigured) {
  sot::testing::StepOptions with_cues;
  with_cues.cues = cues::CueConfig{};
  const auto make = [](const std::string& cues) {
    return [cues] {
      M2TrackParams p;
      p.cues = cues;
      return std::unique_ptr<Tracker>(std::make_unique<M2TrackStyleTracker>(p));
    };
  };
  const sot::testing::ScoredRun raw = run();
  const sot::testing::ScoredRun never = sot::testing::run_tracker(*dataset_, cars_, make("never"), with_cues);
  const sot::testing::ScoredRun sparse = sot::testing::run_tracker(*dataset_, cars_, make("sparse"), with_cues);
  const sot::testing::ScoredRun again = sot::testing::run_tracker(*dataset_, cars_, make("sparse"), with_cues);
  EXPECT_EQ(never.counts, raw.counts);
  for (std::size_t t = 0; t < raw.boxes.size(); ++t)
    for (std::size_t i = 0; i < raw.boxes[t].size(); ++i) {
      EXPECT_EQ(never.boxes[t][i].center, raw.boxes[t][i].center);
      EXPECT_TRUE(sparse.boxes[t][i].is_valid());
      EXPECT_EQ(sparse.boxes[t][i].center, again.boxes[t][i].center);
    }
  EXPECT_NE(sparse.counts, raw.counts);  // the cues change some steps
  EXPECT_LT(sparse.fallbacks, raw.fallbacks);
}

TEST_F(M2TrackTiny, DeterministicAndFinite) {
  const sot::testing::ScoredRun a = run(), b = run();
  ASSERT_EQ(a.boxes.size(), b.boxes.size());
  for (std::size_t t = 0; t < a.boxes.size(); ++t) {
    ASSERT_EQ(a.boxes[t].size(), b.boxes[t].size());
    for (std::size_t i = 0; i < a.boxes[t].size(); ++i) {
      EXPECT_TRUE(a.boxes[t][i].is_valid());
      EXPECT_EQ(a.boxes[t][i].center, b.boxes[t][i].center);
      EXPECT_EQ(a.boxes[t][i].orientation.coeffs(), b.boxes[t][i].orientation.coeffs());
    }
  }
  EXPECT_EQ(a.counts, b.counts);
}

}  // namespace

// Training and inference of the learned trackers on the tiny preset (a few steps each): the loss
// goes down, save -> load reproduces the predictions, a killed and resumed training equals an
// uninterrupted one from the checkpoint on, inference is deterministic, bad weights files error.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <random>
#include <thread>

#include <gtest/gtest.h>

#include "datasets/nuscenes/dataset.hpp"
#include "datasets/nuscenes/tracklets.hpp"
#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "tests/support/tracker_scoring.hpp"
#include "src/trackers/learned/learned.hpp"
#include "src/training/train.hpp"
#include "src/trackers/registry.hpp"
#include "tests/support/scratch_dir.hpp"

namespace sot::training {
namespace {

using namespace sot::trackers;
using namespace sot::trackers::learned;

namespace fs = std::filesystem;

std::string model_test_name(const ::testing::TestParamInfo<std::string>& p) {
  return p.param == "p2p-lite" ? "P2PLite" : "M2TrackLite";
}

/// A fresh path `name` in the program's scratch folder (removed when the program ends).
fs::path scratch(const std::string& name) {
  static const sot::testing::ScratchDir root("learned-test");
  const fs::path p = root.path() / name;
  fs::remove_all(p);
  return p;
}

/// A few steps on a fixed subset of tiny's pairs.
TrainConfig tiny_config(const std::string& model, const std::string& out) {
  TrainConfig c;
  c.model = model;
  c.out = out;
  c.data.dataroot = SOTBENCH_TINY_ROOT;
  c.data.version = "v1.0-synth-tiny";
  c.data.split = "val";
  c.data.max_pairs = 24;
  c.points = 64;
  c.batch = 8;
  c.max_steps = 45;
  c.lr = 2e-3;
  c.lr_final = 2e-3;
  c.seed = 5;
  c.threads = 1;
  c.checkpoint_every = 1000;
  return c;
}

double mean(const std::vector<double>& v, std::size_t from, std::size_t to) {
  return std::accumulate(v.begin() + static_cast<long>(from), v.begin() + static_cast<long>(to), 0.0) / static_cast<double>(to - from);
}

struct Trained {
  TrainConfig config;
  TrainResult result;
};

/// One training per model, shared by the tests below.
const Trained& trained(const std::string& model) {
  static std::map<std::string, Trained> runs;
  if (!runs.count(model)) {
    Trained t{tiny_config(model, scratch("train-" + model).string()), {}};
    t.result = train(t.config, "tiny-config");
    runs[model] = t;
  }
  return runs[model];
}

class Training : public ::testing::TestWithParam<std::string> {};

TEST_P(Training, LossGoesDownAndSaveThenLoadGivesIdenticalPredictions) {
  const TrainResult& r = trained(GetParam()).result;
  ASSERT_EQ(r.steps, 45);
  ASSERT_EQ(r.losses.size(), 45u);
  // Both losses hold cross-entropies whose floor is far above 0 (m2track-lite two): a smaller drop.
  const double first = mean(r.losses, 0, 9), last = mean(r.losses, 36, 45);
  EXPECT_LT(last, (GetParam() == "p2p-lite" ? 0.8 : 0.9) * first) << "first 9 steps " << first << ", last 9 " << last;
  for (const char* f : {"weights.pt", "checkpoint.pt", "loss.csv", "loss.png", "config.json"})
    EXPECT_TRUE(fs::is_regular_file(fs::path(trained(GetParam()).config.out) / f)) << f;

  // save -> load: the weights file gives the trained network's predictions bit for bit
  clear_weights_cache();
  const Prediction p = predict(parse_model_kind(GetParam(), "", ""), r.weights, 0, r.probe_rows, r.probe_context, r.probe_batch);
  ASSERT_EQ(p.motion.size(), r.probe_motion.size());
  EXPECT_EQ(p.motion, r.probe_motion);
  // and the trained weights are not the untrained ones
  const Prediction untrained = predict(parse_model_kind(GetParam(), "", ""), "", 5, r.probe_rows, r.probe_context, r.probe_batch);
  EXPECT_NE(untrained.motion, r.probe_motion);
}

TEST_P(Training, KilledAndResumedEqualsUninterrupted) {
  TrainConfig straight = tiny_config(GetParam(), scratch("straight-" + GetParam()).string());
  straight.max_steps = 6;
  const TrainResult a = train(straight, "c");
  TrainConfig pieces = straight;
  pieces.out = scratch("pieces-" + GetParam()).string();
  TrainOptions stop;
  stop.stop_after_step = 3;  // as if killed after step 3's checkpoint
  const TrainResult first = train(pieces, "c", stop);
  EXPECT_EQ(first.steps, 3);
  EXPECT_FALSE(fs::exists(fs::path(pieces.out) / "weights.pt"));
  EXPECT_THROW(train(pieces, "c"), InputError);  // a training is there: --resume needed
  TrainOptions resume;
  resume.resume = true;
  {  // A checkpoint changed on disk does not resume; the sound one does.
    const fs::path checkpoint = fs::path(pieces.out) / "checkpoint.pt";
    const std::string sound = read_file(checkpoint.string());
    std::string damaged = sound;
    damaged[damaged.size() / 2] = static_cast<char>(damaged[damaged.size() / 2] ^ 0x01);
    write_file_atomically(checkpoint.string(), damaged);
    try {
      train(pieces, "c", resume);
      ADD_FAILURE() << "resumed from a damaged checkpoint";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("checkpoint.pt: entry"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("CRC-32 differs"), std::string::npos) << e.what();
    }
    write_file_atomically(checkpoint.string(), sound);
  }
  const TrainResult b = train(pieces, "c", resume);
  EXPECT_EQ(b.start_step, 3);
  EXPECT_EQ(b.steps, 6);
  EXPECT_EQ(a.losses, b.losses);  // steps 1-3 from the checkpoint's log, 4-6 recomputed
  EXPECT_EQ(a.probe_motion, b.probe_motion);
  // Another config cannot resume this checkpoint.
  TrainConfig other = pieces;
  other.lr = 1e-4;
  try {
    train(other, "c", resume);
    ADD_FAILURE() << "resumed with another config";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("another config (key 'lr' differs)"), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Models, Training, ::testing::Values("p2p-lite", "m2track-lite"),
                         model_test_name);

class Inference : public ::testing::TestWithParam<std::string> {};

std::vector<Box> run_tracklets(const std::string& model, const std::string& weights, int count) {
  const nuscenes::Dataset d = nuscenes::Dataset::open(SOTBENCH_TINY_ROOT, "v1.0-synth-tiny");
  const contracts::TrackletSet set = nuscenes::build_tracklets(d, {"val", {}});
  register_builtin_trackers();
  const TrackerSpec& spec = registry().at(model);
  std::vector<Box> boxes;
  for (int i = 0; i < count && i < static_cast<int>(set.tracklets.size()); ++i) {
    auto tracker = spec.make(nlohmann::json{{"weights", weights}}, "params");
    for (const runner::FrameResult& f : sot::testing::track_tracklet(d, set.tracklets[static_cast<std::size_t>(i)], *tracker).frames)
      boxes.push_back(f.output.box);
  }
  return boxes;
}

bool same(const std::vector<Box>& a, const std::vector<Box>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].center != b[i].center || a[i].orientation.coeffs() != b[i].orientation.coeffs()) return false;
  return true;
}

TEST_P(Inference, RunsUnderTheRunnerDeterministicallyOnAnyThread) {
  const std::string weights = "";  // the untrained network: the same work as trained weights
  const std::vector<Box> a = run_tracklets(GetParam(), weights, 4);
  ASSERT_GT(a.size(), 8u);
  for (const Box& b : a) EXPECT_TRUE(b.is_valid());
  EXPECT_TRUE(same(a, run_tracklets(GetParam(), weights, 4)));
  std::vector<Box> b, c;
  std::thread t1([&] { b = run_tracklets(GetParam(), weights, 4); });
  std::thread t2([&] { c = run_tracklets(GetParam(), weights, 4); });
  t1.join();
  t2.join();
  EXPECT_TRUE(same(a, b));
  EXPECT_TRUE(same(a, c));
}

// Forward passes on two threads at once give the one-thread answers bit for bit, whichever BLAS is
// under libtorch (the serial OpenBLAS shares buffers between callers: its calls are serialised).
TEST_P(Inference, ConcurrentForwardPassesEqualSerialOnes) {
  const ModelKind kind = parse_model_kind(GetParam(), "", "");
  constexpr int kPoints = 256, kCalls = 60;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0F, 1.0F);
  std::vector<std::vector<float>> rows(kCalls);
  for (auto& r : rows) {
    r.resize(static_cast<std::size_t>(2 * kPoints * kPointChannels));
    for (float& x : r) x = u(rng);
  }
  std::vector<float> context(kContextChannels, 0.0F);
  context[0] = 1.9F, context[1] = 4.6F, context[2] = 1.7F, context[3] = 1.0F;
  const auto run = [&](int from, int step, std::vector<std::vector<float>>& out) {
    for (int i = from; i < kCalls; i += step) out[static_cast<std::size_t>(i)] = predict(kind, "", 3, rows[static_cast<std::size_t>(i)], context, 1).motion;
  };
  std::vector<std::vector<float>> serial(kCalls), parallel(kCalls);
  run(0, 1, serial);
  for (int repeat = 0; repeat < 3; ++repeat) {
    std::thread a([&] { run(0, 2, parallel); });
    std::thread b([&] { run(1, 2, parallel); });
    a.join();
    b.join();
    for (int i = 0; i < kCalls; ++i) ASSERT_EQ(parallel[static_cast<std::size_t>(i)], serial[static_cast<std::size_t>(i)]) << "call " << i << ", repeat " << repeat;
  }
}

TEST_P(Inference, GroundPointsAreNotTheObjectAndMinPointsHoldsStill) {
  register_builtin_trackers();
  contracts::Frame f0, f1;
  f0.points.xyz = Eigen::Matrix3Xd::Zero(3, 10);
  f1.points.xyz = Eigen::Matrix3Xd::Constant(3, 10, 500.0);  // far away: nothing in the crop
  f1.points.xyz.leftCols(5).setZero();
  f1.points.xyz.leftCols(5).row(2).setConstant(-0.7);  // on the ground under the box: not cropped
  contracts::FirstBox first;
  first.category = "Car";
  first.box = Box::from_yaw({0, 0, 0}, {2, 4, 1.5}, 0.3);
  // min_points 1: no point above the ground holds the box still, without the network.
  auto strict = registry().at(GetParam()).make(nlohmann::json{{"min_points", 1}}, "params");
  strict->init(f0, first);
  const TrackOutput out = strict->track(f1, first.box);
  EXPECT_TRUE(out.fallback);
  EXPECT_EQ(out.points_used, 0);
  EXPECT_TRUE(out.box.center.isApprox(first.box.center));
  EXPECT_TRUE(out.box.orientation.isApprox(first.box.orientation));
  // min_points 0 (the default): the network answers, z and the size never change.
  auto tracker = registry().at(GetParam()).make(nlohmann::json::object(), "params");
  tracker->init(f0, first);
  const TrackOutput net = tracker->track(f1, first.box);
  EXPECT_FALSE(net.fallback);
  EXPECT_EQ(net.box.center.z(), first.box.center.z());
  EXPECT_EQ(net.box.wlh, first.box.wlh);
}

// The moving call's hysteresis, with thresholds that make the untrained network's call certain:
// 0 = always above, 1 = never. Starting at 0 and keeping at 1 alternates moving / static, so each
// frame must equal that of an always-moving or a never-moving tracker given the same inputs.
TEST_P(Inference, MovingCallStartsAtOneThresholdAndStaysAtTheOther) {
  register_builtin_trackers();
  const auto frame = [](int index, double shift) {
    contracts::Frame f;
    f.sample_token = make_token("sample", index);
    f.points.xyz.resize(3, 60);
    for (int i = 0; i < 60; ++i)  // inside the box, above the ground clearance
      f.points.xyz.col(i) = Eigen::Vector3d(-0.8 + 0.027 * i + shift, -1.5 + 0.05 * i, -0.4 + 0.018 * i);
    return f;
  };
  contracts::FirstBox first;
  first.tracklet = make_token("instance", 1);
  first.category = "Car";
  first.box = Box::from_yaw({0, 0, 0}, {2, 4, 1.5}, 0.3);
  const auto make = [&](double start, double keep) {
    auto t = registry().at(GetParam()).make(
        nlohmann::json{{"moving_threshold", start}, {"keep_moving_threshold", keep}, {"recentre_min_m", 0.0}}, "params");
    t->init(frame(0, 0.0), first);
    return t;
  };
  auto always = make(0.0, 0.0), never = make(1.0, 1.0), alternating = make(0.0, 1.0);
  for (int k = 1; k <= 3; ++k) {
    const contracts::Frame f = frame(k, 0.3 * k);
    const Box a = always->track(f, first.box).box, n = never->track(f, first.box).box;
    const Box h = alternating->track(f, first.box).box;
    ASSERT_GT((a.center - n.center).norm(), 1e-6) << "the motion must move the box for the test to say anything";
    const Box& expected = k % 2 == 1 ? a : n;  // frame 1 starts moving, 2 is not kept, 3 starts again
    EXPECT_TRUE(h.center.isApprox(expected.center)) << "frame " << k;
    EXPECT_TRUE(h.orientation.isApprox(expected.orientation)) << "frame " << k;
  }
}

// The start gate (src/trackers/start_gate.hpp): three frames without points hold the box still
// (min_points 1), so the fourth frame's step is the first of a settled box; with start_max_m 0 it
// is refused, with the gate off the same step is taken.
TEST_P(Inference, ASettledBoxRefusesALongFirstStep) {
  register_builtin_trackers();
  const auto frame = [](int index, bool points) {
    contracts::Frame f;
    f.sample_token = make_token("sample", index);
    f.points.xyz.resize(3, points ? 60 : 0);
    for (int i = 0; points && i < 60; ++i) f.points.xyz.col(i) = Eigen::Vector3d(-0.8 + 0.027 * i, -1.5 + 0.05 * i, -0.4 + 0.018 * i);
    return f;
  };
  contracts::FirstBox first;
  first.tracklet = make_token("instance", 2);
  first.category = "Car";
  first.box = Box::from_yaw({0, 0, 0}, {2, 4, 1.5}, 0.3);
  const auto run = [&](int settle) {
    auto t = registry().at(GetParam()).make(
        nlohmann::json{{"min_points", 1}, {"min_template_points", 0}, {"moving_threshold", 0.0}, {"recentre_min_m", 0.0},
                       {"settle_frames", settle}, {"start_max_m", 0.0}},
        "params");
    t->init(frame(0, true), first);
    for (int k = 1; k <= 3; ++k) EXPECT_TRUE(t->track(frame(k, false), first.box).fallback) << "frame " << k;
    return t->track(frame(4, true), first.box);
  };
  const TrackOutput gated = run(3), free = run(0);
  ASSERT_GT((free.box.center - first.box.center).norm(), 1e-6) << "the network must move the box for the test to say anything";
  EXPECT_FALSE(free.fallback);
  EXPECT_TRUE(gated.fallback);
  EXPECT_TRUE(gated.box.center.isApprox(first.box.center));
}

INSTANTIATE_TEST_SUITE_P(Models, Inference, ::testing::Values("p2p-lite", "m2track-lite"),
                         model_test_name);

void expect_weights_error(const std::string& model, const std::string& path, const std::string& text) {
  register_builtin_trackers();
  clear_weights_cache();
  try {
    registry().at(model).make(nlohmann::json{{"weights", path}}, "params");
    ADD_FAILURE() << "no error for " << path;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(text), std::string::npos) << what;
  }
}

TEST(BadWeights, MissingDirectoryGarbageTruncatedAndOtherModel) {
  const fs::path dir = scratch("bad-weights");
  fs::create_directories(dir);
  expect_weights_error("p2p-lite", (dir / "none.pt").string(), "none.pt");
  expect_weights_error("p2p-lite", dir.string(), "is a directory");
  std::ofstream(dir / "garbage.pt") << "this is not a zip archive";
  expect_weights_error("p2p-lite", (dir / "garbage.pt").string(), "not a torch weights archive");
  std::ofstream(dir / "empty.pt").close();
  expect_weights_error("p2p-lite", (dir / "empty.pt").string(), "empty weights file");
  TrainConfig one_step = tiny_config("p2p-lite", (dir / "train").string());
  one_step.max_steps = 1;
  one_step.data.max_pairs = 4;
  const std::string good = train(one_step, "c").weights;
  std::ifstream in(good, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir / "truncated.pt", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  expect_weights_error("p2p-lite", (dir / "truncated.pt").string(), "not a torch weights archive");
  expect_weights_error("m2track-lite", good, "weights of \"p2p-lite\", expected 'm2track-lite'");
  // One byte changed inside a tensor's data: the archive still opens, its entry's CRC-32 differs.
  std::string flipped = bytes;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x10);
  std::ofstream(dir / "flipped.pt", std::ios::binary) << flipped;
  expect_weights_error("p2p-lite", (dir / "flipped.pt").string(), "CRC-32 differs from the recorded one");
}

TEST(Registry, BothLearnedTrackersAreRegistered) {
  register_builtin_trackers();
  EXPECT_EQ(learned_trackers_status(), "");
  for (const char* name : {"p2p-lite", "m2track-lite"}) {
    const TrackerSpec* s = registry().find(name);
    ASSERT_NE(s, nullptr) << name;
    EXPECT_NE(s->summary.find("weights"), std::string::npos);
    EXPECT_THROW(s->normalise(nlohmann::json{{"weigths", "x"}}, "p.json"), InputError);
    EXPECT_EQ(s->normalise(nlohmann::json::object(), "p.json")["points"], 0);
  }
}

}  // namespace
}  // namespace sot::training

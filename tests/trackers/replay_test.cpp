// The `replay` tracker: the ground-truth boxes played back through the runner's inner loop come
// back bit for bit (JSON lines and CSV, every tracklet of the tiny preset); one run of a multi-run
// file is picked by tracker / variant; a missing frame is a TrackerError naming the file, the
// tracklet and the sample; bad files and parameters are InputErrors.
#include <fstream>

#include <gtest/gtest.h>

#include "datasets/nuscenes/dataset.hpp"
#include "datasets/nuscenes/tracklets.hpp"
#include "src/contracts/records.hpp"
#include "src/core/error.hpp"
#include "tests/support/tracker_scoring.hpp"
#include "src/trackers/registry.hpp"
#include "src/trackers/replay/replay_tracker.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/input_error.hpp"

namespace {

using namespace sot;
using trackers::ReplayParams;
using trackers::ReplayTracker;
using trackers::TrackerError;

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

contracts::TrackRecordOut record(const std::string& tracker, const std::string& variant, const Token& tracklet, const Token& sample,
                                 const Box& box) {
  contracts::TrackRecordOut r;
  r.run = {tracker, variant};
  r.tracklet = tracklet;
  r.sample = sample;
  r.box = box;
  return r;
}

class ReplayGroundTruth : public ::testing::TestWithParam<bool> {};

TEST_P(ReplayGroundTruth, GivesTheGroundTruthBoxesBackBitForBit) {
  const bool csv = GetParam();
  const nuscenes::Dataset d = nuscenes::Dataset::open(SOTBENCH_TINY_ROOT, "v1.0-synth-tiny");
  const contracts::TrackletSet set = nuscenes::build_tracklets(d, {"all", {}}, {});
  ASSERT_GE(set.tracklets.size(), 5u);
  sot::testing::ScratchDir dir("replay-gt");
  const std::string file = dir / (csv ? "gt.csv" : "gt.jsonl");
  std::string text = csv ? contracts::csv_header({}) + "\n" : "";
  for (const contracts::Tracklet& t : set.tracklets)
    for (const contracts::TrackletFrame& f : t.frames) {
      const auto r = record("gt", "", t.instance_token, f.sample_token, f.gt_box);
      text += (csv ? contracts::format_record_csv(r, {}) : contracts::format_record_jsonl(r)) + "\n";
    }
  write_text(file, text);

  long frames = 0;
  for (const contracts::Tracklet& t : set.tracklets) {
    ReplayTracker tracker(ReplayParams{file, "", ""});
    const runner::TrackletResult result = sot::testing::track_tracklet(d, t, tracker, {.reference = runner::ReferenceMode::previous_result, .points = false, .cues = {}});
    ASSERT_EQ(result.frames.size(), t.frames.size());
    for (std::size_t i = 0; i < t.frames.size(); ++i, ++frames) {
      const Box& got = result.frames[i].output.box;
      const Box& gt = t.frames[i].gt_box;
      EXPECT_EQ(got.center, gt.center) << t.instance_token.str() << " frame " << i;
      EXPECT_EQ(got.orientation.coeffs(), gt.orientation.coeffs()) << t.instance_token.str() << " frame " << i;
      EXPECT_EQ(got.wlh, t.frames[0].gt_box.wlh);  // the protocol keeps the first box's size
    }
  }
  EXPECT_GE(frames, 50);
}

INSTANTIATE_TEST_SUITE_P(Formats, ReplayGroundTruth, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& param_info) { return param_info.param ? std::string("csv") : std::string("jsonl"); });

// A two-frame tracklet of hand-made tokens, boxes that tell the runs apart.
const Token kTracklet = make_token("replay-test-tracklet", 1);
const Token kSample0 = make_token("replay-test-sample", 0), kSample1 = make_token("replay-test-sample", 1);
Box box_at(double x) { return Box::from_yaw({x, 2.0, 0.5}, {1.8, 4.2, 1.5}, 0.25); }

contracts::Frame frame_of(const Token& sample) {
  contracts::Frame f;
  f.sample_token = sample;
  return f;
}

std::string multi_run_file(const sot::testing::ScratchDir& dir) {
  std::string text;
  for (const auto& [tracker, variant, x] : {std::tuple{"A", "", 1.0}, std::tuple{"B", "", 2.0}, std::tuple{"B", "cues", 3.0}})
    for (const Token& s : {kSample0, kSample1}) text += contracts::format_record_jsonl(record(tracker, variant, kTracklet, s, box_at(x))) + "\n";
  write_text(dir / "runs.jsonl", text);
  return dir / "runs.jsonl";
}

double replayed_x(const ReplayParams& p) {
  ReplayTracker tracker(p);
  tracker.init(frame_of(kSample0), {kTracklet, "Car", kSample0, box_at(0)});
  return tracker.track(frame_of(kSample1), box_at(0)).box.center.x();
}

std::string input_error(const ReplayParams& p) {
  return sot::testing::input_error_of([&] { ReplayTracker tracker(p); });
}

TEST(Replay, PicksOneRunOfAMultiRunFile) {
  sot::testing::ScratchDir dir("replay-runs");
  const std::string file = multi_run_file(dir);
  EXPECT_EQ(replayed_x({file, "A", ""}), 1.0);
  EXPECT_EQ(replayed_x({file, "B", ""}), 2.0);  // the exact (tracker, variant) match
  EXPECT_EQ(replayed_x({file, "B", "cues"}), 3.0);
  EXPECT_EQ(replayed_x({file, "", "cues"}), 3.0);
  EXPECT_NE(input_error({file, "", ""}).find("several runs match the file's only run (set \"tracker\" and \"variant\"); the file has: \"A\", \"B\", \"B [cues]\""),
            std::string::npos)
      << input_error({file, "", ""});
  EXPECT_NE(input_error({file, "C", ""}).find("no run matches tracker \"C\" variant \"\""), std::string::npos);
  EXPECT_NE(input_error({file, "A", "cues"}).find("runs.jsonl: no run matches"), std::string::npos);
}

TEST(Replay, AMissingFrameIsATrackerErrorNamingFileTrackletAndSample) {
  sot::testing::ScratchDir dir("replay-missing");
  write_text(dir / "one.jsonl", contracts::format_record_jsonl(record("A", "", kTracklet, kSample0, box_at(1))) + "\n");
  ReplayTracker tracker({dir / "one.jsonl", "", ""});
  tracker.init(frame_of(kSample0), {kTracklet, "Car", kSample0, box_at(0)});
  try {
    tracker.track(frame_of(kSample1), box_at(0));
    FAIL() << "no error";
  } catch (const TrackerError& e) {
    EXPECT_EQ(std::string(e.what()), "replay: " + (dir / "one.jsonl") + " has no record of run \"A\" for tracklet " + kTracklet.str() +
                                         " sample " + kSample1.str());
  }
}

TEST(Replay, BadFilesAreInputErrors) {
  sot::testing::ScratchDir dir("replay-bad");
  EXPECT_NE(input_error({dir / "absent.jsonl", "", ""}).find("absent.jsonl"), std::string::npos);
  EXPECT_NE(input_error({dir.str(), "", ""}).find(dir.str()), std::string::npos);  // a folder
  write_text(dir / "empty.jsonl", "");
  EXPECT_NE(input_error({dir / "empty.jsonl", "", ""}).find("empty.jsonl"), std::string::npos);
  write_text(dir / "garbage.jsonl", "{\"tracklet_token\": 3}\n");
  EXPECT_NE(input_error({dir / "garbage.jsonl", "", ""}).find("garbage.jsonl: line 1"), std::string::npos);
  const std::string line = contracts::format_record_jsonl(record("A", "", kTracklet, kSample0, box_at(1)));
  write_text(dir / "twice.jsonl", line + "\n" + line + "\n");
  EXPECT_NE(input_error({dir / "twice.jsonl", "", ""}).find("twice.jsonl: line 2: a second record of run \"A\" for tracklet"),
            std::string::npos)
      << input_error({dir / "twice.jsonl", "", ""});
}

TEST(Replay, ReadsARewrittenFileAgain) {
  sot::testing::ScratchDir dir("replay-rewrite");
  const std::string file = dir / "r.jsonl";
  const auto write_x = [&](double x, const std::string& pad) {
    write_text(file, contracts::format_record_jsonl(record("A", "", kTracklet, kSample1, box_at(x))) + pad + "\n");
  };
  write_x(1.0, "");
  EXPECT_EQ(replayed_x({file, "", ""}), 1.0);
  write_x(2.5, " ");  // another size, whatever the clock's resolution
  EXPECT_EQ(replayed_x({file, "", ""}), 2.5);
}

TEST(Replay, RegisteredWithoutPoints) {
  trackers::register_builtin_trackers();
  const trackers::TrackerSpec& spec = trackers::registry().at("replay");
  EXPECT_FALSE(spec.uses_points);
  EXPECT_THROW(spec.normalise(nlohmann::json::object(), "exp.json"), InputError);  // predictions is required
  try {
    spec.normalise({{"predictions", "p.jsonl"}, {"run", "A"}}, "exp.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key 'run'"), std::string::npos) << e.what();
  }
  EXPECT_EQ(spec.normalise({{"predictions", "p.jsonl"}}, "exp.json").at("tracker"), "");
}

}  // namespace

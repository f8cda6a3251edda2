// The runner and the engine on a dataset that is not nuScenes: the in-memory dataset of
// tests/support/memory_dataset.hpp, seen only through the dataset contract (src/contracts/dataset.hpp).
// The three steps, a whole run with a cue variant of oracle masks, and its scoring.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "eval/evaluate.hpp"
#include "eval/ope_metrics.hpp"
#include "eval/tracklet_adapter.hpp"
#include "src/contracts/records.hpp"
#include "src/runner/experiment_config.hpp"
#include "src/runner/run_experiment.hpp"
#include "src/runner/run_folder.hpp"
#include "src/runner/steps.hpp"
#include "src/trackers/registry.hpp"
#include "tests/support/memory_dataset.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

using sot::testing::MemoryDataset;

sot::runner::ExperimentConfig memory_config() {
  const nlohmann::json j = {{"dataset", {{"dataroot", "memory"}, {"version", "memory"}}},
                            {"split", "all"},
                            {"trackers", {{{"name", "kalman"}}}},
                            {"variants", {{{"label", "cues-off"}, {"cues", false}}, {{"label", "oracle"}, {"cues", true}, {"masks", "oracle"}}}}};
  return sot::runner::read_experiment_config(j, "memory.json");
}

TEST(MemoryDataset, TheThreeStepsRunOnTheContract) {
  sot::trackers::register_builtin_trackers();
  const MemoryDataset d;
  const sot::contracts::TrackletSet set = d.tracklets({"all", {}, {}});
  ASSERT_EQ(set.tracklets.size(), 1u);
  const sot::contracts::Tracklet& t = set.tracklets[0];
  const sot::runner::Frames raw = sot::runner::frames_of(d, t, true);
  ASSERT_EQ(raw.size(), MemoryDataset::kKeyframes);
  EXPECT_EQ(raw[3]->sample_token, t.frames[3].sample_token);
  EXPECT_EQ(raw[3]->num_cues(), 0u);
  const sot::runner::ExperimentConfig config = memory_config();
  const sot::runner::Frames cued = sot::runner::with_cues(d, raw, t, config.variants[1]);
  for (std::size_t i = 0; i < cued.size(); ++i) EXPECT_GT(cued[i]->num_cues(), 0u) << "oracle masks of the car give cues in frame " << i;
  EXPECT_EQ(sot::runner::with_cues(d, raw, t, config.variants[0])[3], raw[3]) << "cues off: the same frames";
  const auto tracker = sot::trackers::registry().at("kalman").make(nlohmann::json::object(), "test");
  const sot::runner::TrackletResult r = sot::runner::track(t, cued, *tracker);
  ASSERT_EQ(r.frames.size(), MemoryDataset::kKeyframes);
  EXPECT_EQ(r.frames[0].output.box.center, t.frames[0].gt_box.center) << "frame 0 is the first box";
  EXPECT_GT(r.frames[5].points_in_gt_box, t.frames[5].num_lidar_pts) << "the cues add points inside the car's box";
}

TEST(MemoryDataset, AWholeRunIsScoredByTheEngine) {
  sot::trackers::register_builtin_trackers();
  const MemoryDataset d;
  const sot::contracts::TrackletSet set = d.tracklets({"all", {}, {}});
  const sot::runner::ExperimentConfig config = memory_config();
  const sot::testing::ScratchDir dir("memory-run");
  const std::string out = dir / "out";
  const sot::runner::CheckedConfig checked = sot::runner::check_trackers_build(config);
  sot::runner::prepare_run_folder(out, sot::runner::run_header(to_json(config), {}, set.tracklets.size(), {}), false);
  const sot::runner::RunOutcome outcome = sot::runner::run_experiment(d, set, checked, out, {});
  EXPECT_TRUE(outcome.files.failures.empty());
  EXPECT_EQ(outcome.files.records, static_cast<long>(2 * MemoryDataset::kKeyframes));

  const sot::eval::GroundTruth gt = sot::eval::ground_truth_from(set, {"Car"}, {"memory"});
  const sot::eval::GroundTruthIndex index(gt);
  const sot::eval::EvalResult result =
      sot::eval::evaluate(index, {sot::contracts::read_records(outcome.files.predictions, "")}, {});
  ASSERT_EQ(result.runs.size(), 2u);
  const sot::eval::ResultTable* main = nullptr;
  for (const auto& table : result.tables)
    if (table.id == "main") main = &table;
  ASSERT_NE(main, nullptr);
  for (const auto& row : main->rows) {
    ASSERT_EQ(row.cells.size(), 1u);
    EXPECT_EQ(row.cells[0].frames, static_cast<long>(MemoryDataset::kKeyframes)) << row.label;
    const auto scores = sot::eval::finalize(row.cells[0]);
    ASSERT_TRUE(scores);
    EXPECT_GT(scores->success, 0.0) << row.label << ": frame 0 alone scores";
  }
}

}  // namespace

TEST(MemoryDataset, KeyframesByTokenAndTheSmallestCamera) {
  const MemoryDataset d;
  for (std::size_t k = 0; k < MemoryDataset::kKeyframes; ++k) EXPECT_EQ(d.keyframe_of(d.frame(k, false).sample_token), k);
  EXPECT_THROW(d.keyframe_of(sot::make_token("sample", 99)), sot::InputError);
  EXPECT_EQ(d.smallest_camera_image().width, d.frame(0, false).cameras.at(0).width);
  EXPECT_EQ(d.smallest_camera_image().height, d.frame(0, false).cameras.at(0).height);
}

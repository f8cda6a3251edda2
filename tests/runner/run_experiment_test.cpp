// run_experiment in process on the tiny dataset: a tracker that cannot be built is one error
// before any tracking, also under on_error "skip" (which is for what is truly per tracklet), and
// no part is written.
#include <gtest/gtest.h>

#include <filesystem>

#include "datasets/nuscenes/dataset.hpp"
#include "datasets/nuscenes/tracklets.hpp"
#include "src/core/error.hpp"
#include "src/runner/experiment_config.hpp"
#include "src/runner/run_experiment.hpp"
#include "src/runner/run_folder.hpp"
#include "src/trackers/registry.hpp"
#include "src/trackers/tracker.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

/// A plug-in whose parameters read fine and which cannot be built (as a model file that fails to
/// load at construction).
void register_unbuildable() {
  if (sot::trackers::registry().find("unbuildable")) return;
  sot::trackers::TrackerSpec spec;
  spec.name = "unbuildable";
  spec.summary = "test: its constructor fails";
  spec.uses_points = false;
  spec.describe = [] { return nlohmann::ordered_json::object(); };
  spec.normalise = [](const nlohmann::json& j, const std::string&) { return j.is_null() ? nlohmann::json::object() : j; };
  spec.make = [](const nlohmann::json&, const std::string&) -> std::unique_ptr<sot::trackers::Tracker> {
    throw sot::trackers::TrackerError("the model file could not be opened");
  };
  sot::trackers::registry().add(spec);
}

TEST(RunExperiment, ATrackerThatCannotBeBuiltIsOneErrorBeforeTrackingEvenUnderSkip) {
  sot::trackers::register_builtin_trackers();
  register_unbuildable();
  const auto dataset = sot::nuscenes::Dataset::open(SOTBENCH_TINY_ROOT, "v1.0-synth-tiny");
  const auto set = sot::nuscenes::build_tracklets(dataset, {.split = "all", .scene_names = {}});
  ASSERT_FALSE(set.tracklets.empty());
  const nlohmann::json j = {{"dataset", {{"dataroot", SOTBENCH_TINY_ROOT}, {"version", "v1.0-synth-tiny"}}},
                            {"split", "all"},
                            {"on_error", "skip"},
                            {"trackers", {{{"name", "kalman"}}, {{"name", "unbuildable"}}}}};
  const sot::runner::ExperimentConfig config = sot::runner::read_experiment_config(j, "e.json");
  const sot::testing::ScratchDir dir("run-experiment");
  const std::string out = dir / "out";
  // The run takes only a checked config, and the check is where the error is: before any folder or tracking.
  try {
    const sot::runner::CheckedConfig checked = sot::runner::check_trackers_build(config);
    sot::runner::prepare_run_folder(out, sot::runner::run_header(to_json(config), {}, set.tracklets.size(), {}), false);
    (void)sot::runner::run_experiment(dataset, set, checked, out, {});
    ADD_FAILURE() << "the run went ahead";
  } catch (const sot::InputError& e) {
    EXPECT_STREQ(e.what(), "trackers[1]: cannot be built: the model file could not be opened");
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace

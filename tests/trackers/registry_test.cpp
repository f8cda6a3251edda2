// One test over EVERY registered tracker (small_gicp's habit: instantiated over registry().specs(),
// so a tracker merged later is covered without touching this file, except for the table of test
// parameters below, which every tracker needs an entry in). On the generated tiny dataset each
// tracker returns a finite box for every frame, gives the same boxes twice, scores higher with
// previous-GT reference boxes than with its own results, and, if it reads points, beats `kalman`
// on Car Success.
#include <gtest/gtest.h>

#include <cctype>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "datasets/nuscenes/dataset.hpp"
#include "datasets/nuscenes/tracklets.hpp"
#include "eval/evaluate.hpp"
#include "eval/tracklet_adapter.hpp"
#include "src/contracts/records.hpp"
#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "tests/support/tracker_scoring.hpp"
#include "src/trackers/registry.hpp"

namespace {

using sot::runner::ReferenceMode;

std::vector<std::string> tracker_names() {
  sot::trackers::register_builtin_trackers();
  std::vector<std::string> names;
  for (const auto& s : sot::trackers::registry().specs()) names.push_back(s.name);
  return names;
}

struct TinyData {
  sot::nuscenes::Dataset dataset;
  sot::contracts::TrackletSet set;
  std::vector<std::string> categories;
  static const TinyData& get() {
    static const TinyData d = [] {
      auto dataset = sot::nuscenes::Dataset::open(SOTBENCH_TINY_ROOT, "v1.0-synth-tiny");
      sot::nuscenes::SceneSelection all;
      all.split = "all";
      auto set = sot::nuscenes::build_tracklets(dataset, all);
      return TinyData{std::move(dataset), std::move(set), {}};
    }();
    return d;
  }
};

/// How each tracker is tested. Trackers that need external resources (a command, a predictions
/// file, weights) say here where they are; a tracker without an entry fails.
struct TestEntry {
  nlohmann::json params = nlohmann::json::object();
  bool uses_reference = true;  ///< false: the reference box does not change its output (replay)
  /// false: not expected to beat the kalman floor (the external example client; test_params()
  /// says why).
  bool beats_floor = true;
  /// > 0: only the first this many tiny tracklets (a tracker whose every tracklet is a child
  /// process running Python; its protocol is tested in external_test.cpp).
  std::size_t max_tracklets = 0;
};

/// The ground-truth boxes of every tiny tracklet as a predictions file (what `replay` plays back).
std::string ground_truth_predictions() {
  const TinyData& d = TinyData::get();
  const std::string path = ::testing::TempDir() + "/registry_test_replay.jsonl";
  std::string text;
  for (const auto& t : d.set.tracklets)
    for (const auto& f : t.frames) {
      sot::contracts::TrackRecordOut r;
      r.run = {"replay", ""};
      r.tracklet = t.instance_token;
      r.sample = f.sample_token;
      r.box = f.gt_box;
      text += sot::contracts::format_record_jsonl(r) + "\n";
    }
  sot::write_file_atomically(path, text);
  return path;
}

const std::map<std::string, TestEntry>& test_params() {
  static const std::map<std::string, TestEntry> table{
      {"kalman", {}},
      {"p2p-style", {}},
      {"m2track-style", {}},
      // The stdlib example client is a centroid tracker showing the protocol, not a tracker meant to
      // beat the floor (tests/trackers/external_test.cpp tests its plumbing).
      {"external", {{{"command", {"/usr/bin/python3", std::string(SOTBENCH_SOURCE_ROOT) + "/scripts/external_client_stdlib.py"}}},
                    true, false, 12}},
      {"replay", {{{"predictions", ground_truth_predictions()}}, false}},
      // The shipped weights (results/weights/README.md).
      {"p2p-lite", {{{"weights", std::string(SOTBENCH_SOURCE_ROOT) + "/results/weights/p2p-lite/weights.pt"}}}},
      {"m2track-lite", {{{"weights", std::string(SOTBENCH_SOURCE_ROOT) + "/results/weights/m2track-lite/weights.pt"}}}},
  };
  return table;
}

/// Every tracklet's boxes, frame by frame.
using Boxes = std::vector<std::vector<sot::Box>>;

Boxes run_all(const std::string& name, const nlohmann::json& params, ReferenceMode reference, std::size_t max_tracklets = 0) {
  const TinyData& d = TinyData::get();
  const auto& spec = sot::trackers::registry().at(name);
  Boxes out;
  for (const auto& tracklet : d.set.tracklets) {
    if (max_tracklets > 0 && out.size() == max_tracklets) break;
    const auto tracker = spec.make(params, "test parameters");
    const auto result = sot::testing::track_tracklet(d.dataset, tracklet, *tracker, {.reference = reference, .points = spec.uses_points, .cues = {}});
    EXPECT_EQ(result.frames.size(), tracklet.frames.size());
    std::vector<sot::Box> boxes;
    for (const auto& f : result.frames) boxes.push_back(f.output.box);
    out.push_back(std::move(boxes));
  }
  return out;
}

/// OPE Success per category of the boxes (the engine: eval::evaluate).
/// Over the first boxes.size() tracklets (run_all may stop early).
std::map<std::string, double> success(const Boxes& boxes) {
  const TinyData& d = TinyData::get();
  const std::vector<std::string> categories = sot::nuscenes::taxonomy().tracking_categories;
  auto set = d.set;
  set.tracklets.erase(set.tracklets.begin() + static_cast<std::ptrdiff_t>(boxes.size()), set.tracklets.end());
  std::string text;
  for (std::size_t t = 0; t < set.tracklets.size(); ++t)
    for (std::size_t f = 0; f < boxes[t].size(); ++f) {
      sot::contracts::TrackRecordOut r;
      r.run = {"t", ""};
      r.tracklet = d.set.tracklets[t].instance_token;
      r.sample = d.set.tracklets[t].frames[f].sample_token;
      r.box = boxes[t][f];
      text += sot::contracts::format_record_jsonl(r) + "\n";
    }
  const auto gt = sot::eval::ground_truth_from(set, categories, {});
  const sot::eval::GroundTruthIndex index(gt);
  const auto result = sot::eval::evaluate(index, {sot::contracts::parse_records_jsonl(text, "test", "t")}, {});
  std::map<std::string, double> out;
  const auto& row = result.tables.front().rows.front();
  for (std::size_t c = 0; c < categories.size(); ++c)
    if (row.covered[c])
      if (const auto s = sot::eval::finalize(row.cells[c])) out[categories[c]] = s->success;
  out["Mean"] = sot::eval::finalize(row.mean())->success;
  return out;
}

class EveryTracker : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryTracker, FiniteDeterministicAndBetterWithGroundTruthReferences) {
  const std::string name = GetParam();
  const auto entry = test_params().find(name);
  ASSERT_NE(entry, test_params().end()) << "tracker '" << name << "' has no entry in test_params() of " << __FILE__
                                        << ": add its test parameters there";
  const auto& spec = sot::trackers::registry().at(name);
  const std::size_t n = entry->second.max_tracklets;
  const Boxes own = run_all(name, entry->second.params, ReferenceMode::previous_result, n);
  ASSERT_GT(own.size(), 8u);
  for (const auto& boxes : own)
    for (const auto& b : boxes) {
      ASSERT_TRUE(b.center.allFinite() && b.orientation.coeffs().allFinite());
      ASSERT_TRUE(b.wlh.allFinite() && (b.wlh.array() > 0).all());
    }
  const Boxes again = run_all(name, entry->second.params, ReferenceMode::previous_result, n);
  for (std::size_t t = 0; t < own.size(); ++t)
    for (std::size_t f = 0; f < own[t].size(); ++f) {
      ASSERT_EQ(own[t][f].center, again[t][f].center) << "tracklet " << t << " frame " << f;
      ASSERT_EQ(own[t][f].orientation.coeffs(), again[t][f].orientation.coeffs()) << "tracklet " << t << " frame " << f;
    }

  const auto s_own = success(own);
  if (entry->second.uses_reference) {
    const auto s_gt = success(run_all(name, entry->second.params, ReferenceMode::previous_gt, n));
    EXPECT_GT(s_gt.at("Mean"), s_own.at("Mean")) << name << ": previous-GT reference boxes should help";
  }
  if (spec.uses_points && entry->second.beats_floor) {
    const auto s_floor = success(run_all("kalman", test_params().at("kalman").params, ReferenceMode::previous_result));
    EXPECT_GT(s_own.at("Car"), s_floor.at("Car")) << name << " does not beat the kalman floor on Car Success";
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryTracker, ::testing::ValuesIn(tracker_names()),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                           std::string id;
                           for (const char c : param.param) id += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return id;
                         });

TEST(Registry, RejectsDuplicatesAndSuggestsNames) {
  sot::trackers::register_builtin_trackers();
  sot::trackers::register_builtin_trackers();  // idempotent
  EXPECT_NE(sot::trackers::registry().find("kalman"), nullptr);
  EXPECT_FALSE(sot::trackers::registry().find("kalman")->uses_points);
  try {
    (void)sot::trackers::registry().at("kalmn", "e.json", "trackers[0].name");
    FAIL() << "no error";
  } catch (const sot::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'kalman'?"), std::string::npos) << e.what();
  }
  sot::trackers::TrackerSpec dup;
  dup.name = "kalman";
  EXPECT_THROW(sot::trackers::registry().add(dup), std::logic_error);
}

}  // namespace

// Tracker speed, data in memory: the Car tracklets of a generated dataset (default the tests'
// tiny fixture, SOTBENCH_TINY_ROOT; or SOTBENCH_BENCH_ROOT + SOTBENCH_BENCH_VERSION), in tracklet
// order until kMaxTrackedFrames tracked frames (every tracklet of tiny and mini; the val preset's
// 106,751 Car frames with their scans would need more than 24 GB), their frames read once, with or
// without virtual cues (mask files, default cue config), then each tracker run over those
// tracklets per iteration by the runner's tracking loop (runner::track), its previous result as
// the reference (the protocol).
// items_per_second = tracked frames per second on one core (the first frame of a tracklet, its
// init, is not counted but its time is).
//
// Adding a tracker: one BENCHMARK_CAPTURE line per variant at the bottom, naming the registered
// tracker (its default parameters) and whether cues are on.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "datasets/nuscenes/dataset.hpp"
#include "datasets/nuscenes/tracklets.hpp"
#include "src/cues/config.hpp"
#include "src/cues/generator.hpp"
#include "src/masks/mask_source.hpp"
#include "src/runner/steps.hpp"
#include "src/trackers/registry.hpp"

namespace {

using namespace sot;

/// The Car tracklets and their frames, each sample's frame read (and given cues) once.
struct CarFrames {
  struct Sequence {
    contracts::Tracklet tracklet;
    runner::Frames frames;
  };
  std::map<std::string, std::shared_ptr<const contracts::Frame>> by_sample;  ///< keyed by sample token
  std::vector<Sequence> tracklets;
  long tracked_frames = 0;  ///< frames after the first, summed over tracklets
  long points = 0;          ///< points of those frames (raw + cues)
};

constexpr long kMaxTrackedFrames = 10000;

const CarFrames& car_frames(bool with_cues) {
  static std::map<bool, std::unique_ptr<CarFrames>> cache;
  auto& slot = cache[with_cues];
  if (slot) return *slot;
  slot = std::make_unique<CarFrames>();
  const char* root = std::getenv("SOTBENCH_BENCH_ROOT");
  const char* version = std::getenv("SOTBENCH_BENCH_VERSION");
  const auto d = nuscenes::Dataset::open(root ? root : SOTBENCH_TINY_ROOT,
                                         version ? version : (root ? "v1.0-synth-mini" : "v1.0-synth-tiny"));
  const auto set = nuscenes::build_tracklets(d, {}, {"Car"});
  const cues::CueConfig cue_config{};
  for (const auto& t : set.tracklets) {
    if (slot->tracked_frames >= kMaxTrackedFrames) break;
    CarFrames::Sequence s;
    s.tracklet = t;
    for (std::size_t k = 0; k < t.frames.size(); ++k) {
      const std::string key = t.frames[k].sample_token.str();
      auto it = slot->by_sample.find(key);
      if (it == slot->by_sample.end()) {
        contracts::Frame f = d.frame(t.frames[k].keyframe, true);
        if (with_cues) cues::append_cues(f, cues::generate_cues(f, masks::load_masks(f, masks::MaskSource{}), cue_config));
        it = slot->by_sample.emplace(key, std::make_shared<const contracts::Frame>(std::move(f))).first;
      }
      s.frames.push_back(it->second);
      if (k > 0) {
        ++slot->tracked_frames;
        slot->points += static_cast<long>(it->second->num_points());
      }
    }
    slot->tracklets.push_back(std::move(s));
  }
  return *slot;
}

void BM_Tracker(benchmark::State& state, const std::string& name, bool with_cues) {
  trackers::register_builtin_trackers();
  const trackers::TrackerSpec& spec = trackers::registry().at(name);
  const CarFrames& data = car_frames(with_cues);
  for (auto _ : state) {
    for (const auto& t : data.tracklets) {
      const auto tracker = spec.make(nlohmann::json::object(), "");
      // The runner's one tracking loop (its previous result as the reference), without the GT-box
      // point counts, which are the runner's, not the tracker's, work.
      benchmark::DoNotOptimize(runner::track(t.tracklet, t.frames, *tracker, runner::ReferenceMode::previous_result, false));
    }
  }
  state.SetItemsProcessed(state.iterations() * data.tracked_frames);
  state.counters["tracklets"] = static_cast<double>(data.tracklets.size());
  state.counters["points_per_frame"] = static_cast<double>(data.points) / static_cast<double>(std::max(data.tracked_frames, 1L));
}

}  // namespace

BENCHMARK_CAPTURE(BM_Tracker, p2p_style_cues, std::string("p2p-style"), true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Tracker, p2p_style_raw, std::string("p2p-style"), false)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();

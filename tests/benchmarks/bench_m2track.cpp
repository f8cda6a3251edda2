// Speed of `m2track-style` on one core, data in memory: the Car tracklets of a generated dataset
// (SOTBENCH_BENCH_DATAROOT with SOTBENCH_BENCH_VERSION, e.g. data/mini v1.0-synth-mini; default:
// the tests' tiny fixture, build/tests/fixtures/tiny, which exists while ctest runs), their frames read and given their virtual cues
// (the dataset's mask files, default cue config) before timing, then the tracker run over every
// frame with its own previous boxes as references (the protocol) by the runner's tracking loop
// (runner::track). Argument: cues on (1) / off (0).
// Counters: frames/s (items_per_second), mean points per frame, fallback share.
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "datasets/nuscenes/tracklets.hpp"
#include "src/cues/generator.hpp"
#include "src/masks/mask_source.hpp"
#include "src/runner/steps.hpp"
#include "src/trackers/m2track_style/m2track_style.hpp"

namespace {

struct LoadedTracklet {
  sot::contracts::Tracklet tracklet;  ///< its first kMaxFrames frames at most
  sot::runner::Frames frames;
};

// At most kMaxFrames frames of Car tracklets with at least 2 frames, in tracklet order.
constexpr std::size_t kMaxFrames = 150;

std::vector<LoadedTracklet> load(bool cues) {
  const char* root = std::getenv("SOTBENCH_BENCH_DATAROOT");
  const char* version = std::getenv("SOTBENCH_BENCH_VERSION");
  const auto d = sot::nuscenes::Dataset::open(root ? root : SOTBENCH_TINY_ROOT, version ? version : "v1.0-synth-tiny");
  const auto set = sot::nuscenes::build_tracklets(d, sot::nuscenes::SceneSelection{}, {"Car"});
  std::vector<LoadedTracklet> out;
  std::size_t frames = 0;
  for (const auto& t : set.tracklets) {
    if (t.frames.size() < 2 || frames >= kMaxFrames) continue;
    LoadedTracklet l;
    l.tracklet = t;
    l.tracklet.frames.clear();
    for (const auto& tf : t.frames) {
      if (frames >= kMaxFrames) break;
      l.tracklet.frames.push_back(tf);
      sot::contracts::Frame f = d.frame(tf.keyframe, true);
      if (cues) sot::cues::append_cues(f, sot::cues::generate_cues(f, sot::masks::load_masks(f, sot::masks::MaskSource{}), {}));
      f.sensor_points = {};  // not read by the tracker; halves the memory
      f.cameras.clear();
      l.frames.push_back(std::make_shared<const sot::contracts::Frame>(std::move(f)));
      ++frames;
    }
    out.push_back(std::move(l));
  }
  return out;
}

const std::vector<LoadedTracklet>& tracklets(bool cues) {
  static const std::vector<LoadedTracklet> with = load(true), without = load(false);
  return cues ? with : without;
}

void BM_M2TrackCarFrames(benchmark::State& state) {
  const std::vector<LoadedTracklet>* loaded = nullptr;
  try {
    loaded = &tracklets(state.range(0) != 0);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const auto& data = *loaded;
  const sot::trackers::M2TrackParams params;
  std::int64_t frames = 0, fallbacks = 0, points = 0;
  for (auto _ : state) {
    for (const auto& t : data) {
      sot::trackers::M2TrackStyleTracker tracker(params);
      // The runner's one tracking loop, without the GT-box point counts (the runner's work).
      const sot::runner::TrackletResult r =
          sot::runner::track(t.tracklet, t.frames, tracker, sot::runner::ReferenceMode::previous_result, false);
      for (std::size_t i = 1; i < r.frames.size(); ++i) {
        fallbacks += r.frames[i].output.fallback ? 1 : 0;
        points += static_cast<std::int64_t>(t.frames[i]->num_points());
        ++frames;
      }
      benchmark::DoNotOptimize(r);
    }
  }
  state.SetItemsProcessed(frames);
  state.counters["points_per_frame"] = frames ? static_cast<double>(points) / static_cast<double>(frames) : 0.0;
  state.counters["fallback_share"] = frames ? static_cast<double>(fallbacks) / static_cast<double>(frames) : 0.0;
}
BENCHMARK(BM_M2TrackCarFrames)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

// Costs of the track cache (src/runner/track_cache.hpp) on one core: the program's identity (once
// per process), a keyframe's key ingredients on the real keyframe of tests/data/real-frame (34,688
// points) with the scan's bytes hashed (points read) or not, against a stat of the scan (size and
// mtime, the cheaper identity not used), and a hit (the entry of a 20-frame tracklet read, checked
// and decoded).
#include <sys/stat.h>

#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "datasets/nuscenes/dataset.hpp"
#include "datasets/nuscenes/tables_io.hpp"
#include "datasets/nuscenes/keyframes.hpp"
#include "src/core/program_identity.hpp"
#include "src/runner/track_cache.hpp"
#include "tests/support/real_frame_dataset.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

struct RealFrame {
  sot::testing::ScratchDir dir{"bench-track-cache"};
  sot::contracts::Frame frame;
};

const RealFrame& real_frame() {
  static const RealFrame* input = [] {
    auto* in = new RealFrame;
    const auto t = sot::testing::real_frame_tables();
    sot::nuscenes::write_tables(t, in->dir.str(), "v1.0-real-frame");
    sot::testing::copy_real_frame_files(in->dir.str(), t);
    const auto d = sot::nuscenes::Dataset::open(in->dir.str(), "v1.0-real-frame");
    const auto keyframes = sot::nuscenes::sample_keyframes(d, {"scene-0061"});
    in->frame = d.frame(keyframes.at(0).keyframe, false);
    return in;
  }();
  return *input;
}

void BM_ProgramIdentity(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(sot::compute_program_identity());
}
BENCHMARK(BM_ProgramIdentity)->Unit(benchmark::kMillisecond);

// Argument: 1 = the scan's bytes hashed (a run that reads the scans), 0 = geometry and paths only.
void BM_KeyframeKeyParts(benchmark::State& state) {
  const RealFrame& in = real_frame();
  const std::vector<sot::runner::CueVariant> variants(1);  // cues off: no mask fingerprint
  for (auto _ : state) benchmark::DoNotOptimize(sot::runner::keyframe_key_parts(in.frame, state.range(0) == 1, variants, {}));
}
BENCHMARK(BM_KeyframeKeyParts)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_ScanStat(benchmark::State& state) {
  const RealFrame& in = real_frame();
  for (auto _ : state) {
    struct stat st {};
    benchmark::DoNotOptimize(::stat(in.frame.lidar_path.c_str(), &st));
  }
}
BENCHMARK(BM_ScanStat)->Unit(benchmark::kMicrosecond);

void BM_TrackCacheHit(benchmark::State& state) {
  sot::testing::ScratchDir dir("bench-track-cache-hit");
  sot::runner::TrackCache cache(dir / "cache");
  const sot::Hash128 key{1, 2};
  const std::string path = cache.entry_path("0123456789abcdef0123456789abcdef", key);
  cache.store(path, key, std::vector<sot::runner::CachedFrame>(20));
  for (auto _ : state) benchmark::DoNotOptimize(cache.load(path, key, 20));
}
BENCHMARK(BM_TrackCacheHit)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

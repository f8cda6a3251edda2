// Parsing one MVP / MVCTrack virtual-point file (src/core/npy_dict.hpp) on one core: the bytes
// cues::mvp_npy_bytes writes for 30,000 virtual points and 3,000 foreground points (1.9 MB, the
// size of a real file), parsed from memory, and read from a file in the page cache.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "src/core/atomic_file.hpp"
#include "src/core/npy_dict.hpp"
#include "src/cues/mvp_export.hpp"

namespace {

const std::string& file_bytes() {
  static const std::string bytes = [] {
    const std::vector<std::string> classes = {"car", "truck", "bus", "trailer", "construction_vehicle",
                                              "pedestrian", "motorcycle", "bicycle", "traffic_cone", "barrier"};
    sot::contracts::Frame frame;
    const int scan = 34688;
    frame.sensor_points.xyz.resize(3, scan);
    for (int i = 0; i < scan; ++i) {
      frame.sensor_points.xyz.col(i) << std::sin(i * 0.01) * 40.0, std::cos(i * 0.01) * 40.0, 0.01 * (i % 300);
      frame.sensor_points.intensity.push_back(static_cast<float>(i % 256));
    }
    sot::cues::CueSet set;
    for (int m = 0; m < 50; ++m) set.masks.push_back({m % 6, m, classes[static_cast<std::size_t>(m % 10)], 0.5f + 0.01f * static_cast<float>(m), 60, 20.0, 600, ""});
    for (int i = 0; i < 30000; ++i) {
      sot::cues::Cue c;
      c.lidar_xyz << std::sqrt(1.0 + i), -i / 3.0e3, 1.0 / (1.0 + i);
      c.mask = i % 50, c.camera = c.mask % 6;  // mask m belongs to camera m % 6
      set.cues.push_back(c);
    }
    for (int i = 0; i < 3000; ++i) {
      const int m = (i * 7) % 50;
      set.foreground.push_back({(i * 11) % scan, m % 6, m});
    }
    return sot::cues::mvp_npy_bytes(frame, set, classes);
  }();
  return bytes;
}

void BM_ParseMvpFile(benchmark::State& state) {
  const std::string& bytes = file_bytes();
  for (auto _ : state) {
    const sot::npy::Dict d = sot::npy::parse_npy_dict(bytes, "bench.npy");
    benchmark::DoNotOptimize(d.arrays.size());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
  state.counters["file_MB"] = static_cast<double>(bytes.size()) / 1e6;
}
BENCHMARK(BM_ParseMvpFile)->Unit(benchmark::kMillisecond);

void BM_ReadMvpFile(benchmark::State& state) {
  const std::string path = "/tmp/sotbench-bench-npy-dict.pcd.bin.pkl.npy";
  sot::write_file_atomically(path, file_bytes());
  for (auto _ : state) {
    const sot::npy::Dict d = sot::npy::read_npy_dict(path);
    benchmark::DoNotOptimize(d.arrays.size());
  }
  std::remove(path.c_str());
}
BENCHMARK(BM_ReadMvpFile)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

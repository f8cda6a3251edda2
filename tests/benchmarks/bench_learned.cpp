// Inference speed of the learned trackers, one core: one track() call (both crops, the point
// draws, the network on one torch thread, the box update) on a keyframe-sized cloud with a car
// 20 m ahead, raw only or with its virtual cues. The weights do not change the work, so the
// untrained network is used. Frames per second = items_per_second.
//   build/tests/bench_learned
#include <benchmark/benchmark.h>

#include "src/core/splitmix.hpp"
#include "src/trackers/learned/learned.hpp"

namespace {

using namespace sot;

double uniform(std::uint64_t& s) {
  s = splitmix64(s);
  return static_cast<double>(s >> 11) * 0x1.0p-53;
}

/// 34,000 scan points (a real keyframe has ~34,700), 150 of them on a car 20 m ahead, and with
/// cues 120 more on the car (lambda 120, one mask) plus 840 elsewhere (seven other masks).
contracts::Frame frame(bool cues, const Box& car) {
  std::uint64_t s = 1;
  const int scan = 34000, on_car = 150, car_cues = cues ? 120 : 0, other_cues = cues ? 840 : 0;
  Eigen::Matrix3Xd xyz(3, scan + car_cues + other_cues);
  for (int i = 0; i < xyz.cols(); ++i) {
    const bool target = i < on_car || (i >= scan && i < scan + car_cues);
    if (target) {
      const Eigen::Vector3d local((uniform(s) - 0.5) * car.length(), (uniform(s) - 0.5) * car.width(), (uniform(s) - 0.5) * car.height());
      xyz.col(i) = car.center + car.orientation * local;
    } else {
      const double r = 2 + 70 * uniform(s), a = 2 * M_PI * uniform(s);
      xyz.col(i) = Eigen::Vector3d(r * std::cos(a), r * std::sin(a), -1.8 + 3 * uniform(s));
    }
  }
  contracts::Frame f;
  f.points.xyz = xyz;
  f.source.assign(static_cast<std::size_t>(xyz.cols()), contracts::PointSource::raw);
  return f;
}

void BM_Track(benchmark::State& state) {
  const auto kind = state.range(0) == 0 ? trackers::learned::ModelKind::p2p_lite : trackers::learned::ModelKind::m2track_lite;
  const bool cues = state.range(1) != 0;
  const Box car = Box::from_yaw({20, 0, 0}, {1.9, 4.6, 1.7}, 0.1);
  const contracts::Frame f = frame(cues, car);
  trackers::learned::LearnedParams params;
  params.points = 256;
  const auto tracker_ptr = trackers::learned::make_learned_tracker(kind, params);
  trackers::Tracker& tracker = *tracker_ptr;
  contracts::FirstBox first;
  first.category = "Car";
  first.box = car;
  tracker.init(f, first);
  Box reference = car;
  reference.center.x() += 0.4;
  for (auto _ : state) benchmark::DoNotOptimize(tracker.track(f, reference));
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(trackers::learned::model_name(kind) + (cues ? " with cues" : " raw"));
}
BENCHMARK(BM_Track)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

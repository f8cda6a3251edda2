// Box-pair overlaps per second on one core: the convex-clipping fast path, Boost.Geometry (the
// oracle), and the full overlap from two sot::Box (including yaw extraction and preparation).
// Pairs are tracking-like: a prediction near its ground truth (shift up to 1.5 m, yaw +-0.4 rad),
// so nearly every pair intersects (the bounding-circle early-out rarely fires).
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "eval/overlap.hpp"

namespace {

using sot::eval::PreparedBox;

struct Pairs {
  std::vector<sot::Box> gt, pred;
  std::vector<PreparedBox> pgt, ppred;
};

const Pairs& pairs() {
  static const Pairs p = [] {
    Pairs out;
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> pos(-1000, 1000), shift(-1.5, 1.5), size(0.5, 6), yaw(-M_PI, M_PI), dyaw(-0.4, 0.4);
    for (int i = 0; i < 4096; ++i) {
      const sot::Box g = sot::Box::from_yaw({pos(rng), pos(rng), 1.0}, {size(rng), size(rng), 1.7}, yaw(rng));
      const sot::Box q = sot::Box::from_yaw(g.center + Eigen::Vector3d(shift(rng), shift(rng), 0.2 * shift(rng)), g.wlh,
                                            g.yaw() + dyaw(rng));
      out.gt.push_back(g);
      out.pred.push_back(q);
      out.pgt.push_back(PreparedBox::from(g));
      out.ppred.push_back(PreparedBox::from(q));
    }
    return out;
  }();
  return p;
}

void BM_OverlapClipping(benchmark::State& state) {
  const Pairs& p = pairs();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sot::eval::overlap(p.pgt[i], p.ppred[i], sot::eval::OverlapMode::reference));
    i = (i + 1) & 4095;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_OverlapClipping);

void BM_OverlapBoostGeometry(benchmark::State& state) {
  const Pairs& p = pairs();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sot::eval::overlap_boost(p.pgt[i], p.ppred[i], sot::eval::OverlapMode::reference));
    i = (i + 1) & 4095;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_OverlapBoostGeometry);

// What the engine does per frame: prepare the predicted box (yaw, footprint) then overlap and
// error against the prepared ground truth.
void BM_FrameScore(benchmark::State& state) {
  const Pairs& p = pairs();
  std::size_t i = 0;
  for (auto _ : state) {
    const PreparedBox q = PreparedBox::from(p.pred[i]);
    benchmark::DoNotOptimize(sot::eval::overlap(p.pgt[i], q, sot::eval::OverlapMode::reference));
    benchmark::DoNotOptimize(sot::eval::center_error(p.pgt[i], q, sot::eval::ErrorMode::center3d));
    i = (i + 1) & 4095;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FrameScore);

// Both boxes from sot::Box every time.
void BM_OverlapFromBoxes(benchmark::State& state) {
  const Pairs& p = pairs();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sot::eval::overlap(p.gt[i], p.pred[i], sot::eval::OverlapMode::reference));
    i = (i + 1) & 4095;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_OverlapFromBoxes);

}  // namespace

BENCHMARK_MAIN();

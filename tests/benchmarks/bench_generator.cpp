// Speed of the dataset generator per keyframe on one core: one LIDAR_TOP scan, and the six
// cameras' masks (render without appearance + simulated segmentor, no JPEG), on a `mini` scene.
// Run: build/tests/bench_generator (the budget: a keyframe <= 50 ms on one core).
#include <benchmark/benchmark.h>

#include "datasets/synth/camera_view.hpp"
#include "datasets/synth/config.hpp"
#include "datasets/synth/lidar.hpp"
#include "datasets/synth/random.hpp"
#include "datasets/synth/rig.hpp"
#include "datasets/synth/segmentor.hpp"
#include "datasets/synth/world.hpp"

namespace {

using namespace sot::synth;

struct Fixture {
  GeneratorConfig config = builtin_preset("mini");
  SceneWorld world = build_scene_world(config.world, derive_seed(0, {0, 1}), 20.0);
  LidarSimulator lidar{config.lidar, nuscenes_rig()};
  SegmentorParams seg = config.segmentor;
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

double time_of(int i) { return 0.5 * (i % 40); }

sot::PointCloud scan(Fixture& f, double t, int i) {
  const Eigen::Vector2d ego = f.world.ego_pose(t).translation().head<2>();
  const WorldSnapshot snap = f.world.snapshot(t, ego, f.config.lidar.max_range_m + 10.0);
  return f.lidar.scan(snap, [&](double tt) { return f.world.ego_pose(tt); }, t, &f.world.ground, static_cast<std::uint64_t>(i));
}

std::size_t masks(Fixture& f, double t, int i, RenderedView& view) {
  const Rig& rig = nuscenes_rig();
  const Eigen::Vector2d ego = f.world.ego_pose(t).translation().head<2>();
  std::size_t instances = 0;
  RenderOptions options;
  options.appearance = false;
  for (std::size_t c = 0; c < 6; ++c) {
    const double tc = t + 1e-6 * static_cast<double>(rig.cameras[c].timestamp_offset_us);
    RenderCamera cam;
    cam.intrinsic = rig.cameras[c].intrinsic;
    cam.cam2global = f.world.ego_pose(tc) * sot::make_transform(rig.cameras[c].translation, rig.cameras[c].rotation);
    const WorldSnapshot snap = f.world.snapshot(tc, ego, 150.0);
    render_view_into(cam, snap, static_cast<int>(f.world.agents.size()), options, view);
    std::vector<ViewObject> objects(f.world.agents.size());
    for (std::size_t a = 0; a < objects.size(); ++a) {
      objects[a].segmentor_class = f.world.agents[a].segmentor_class;
      objects[a].distance = (f.world.agents[a].box_at(tc).center - cam.cam2global.translation()).norm();
    }
    instances += simulate_segmentor(view, objects, f.seg, static_cast<std::uint64_t>(i * 6 + c)).instances.size();
  }
  return instances;
}

void BM_LidarScan(benchmark::State& state) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(scan(f, time_of(i), i).size()), ++i;
}
BENCHMARK(BM_LidarScan)->Unit(benchmark::kMillisecond);

void BM_SixCameraMasks(benchmark::State& state) {
  Fixture& f = fixture();
  RenderedView view;
  int i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(masks(f, time_of(i), i, view)), ++i;
}
BENCHMARK(BM_SixCameraMasks)->Unit(benchmark::kMillisecond);

void BM_Keyframe(benchmark::State& state) {
  Fixture& f = fixture();
  RenderedView view;
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(scan(f, time_of(i), i).size());
    benchmark::DoNotOptimize(masks(f, time_of(i), i, view));
    ++i;
  }
}
BENCHMARK(BM_Keyframe)->Unit(benchmark::kMillisecond);

void BM_SceneWorld(benchmark::State& state) {
  const auto config = builtin_preset("mini");
  std::uint64_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(build_scene_world(config.world, derive_seed(0, {i++, 1}), 20.0).agents.size());
}
BENCHMARK(BM_SceneWorld)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

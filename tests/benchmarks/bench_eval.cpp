// End to end on the paper's scale: 117,278 frames (Table I per-category counts) of synthetic
// tracklets, one tracker's predictions in a JSONL (or CSV) file; one iteration = read and parse
// the file + match to the ground truth + score every frame + every table + write every report
// file (Markdown, LaTeX, CSV, JSON, 12 PNG plots). Also the same without plots, and parsing alone.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <random>

#include "eval/evaluate.hpp"
#include "src/contracts/records.hpp"
#include "eval/report.hpp"
#include "src/core/atomic_file.hpp"

namespace {

using namespace sot::eval;

struct Fixture {
  GroundTruth gt;
  std::string dir, jsonl, csv;
};

bool fixture_made = false;

const Fixture& fixture() {
  static const Fixture f = [] {
    fixture_made = true;
    Fixture x;
    x.gt.categories = {"Car", "Pedestrian", "Truck", "Trailer", "Bus"};
    x.gt.protocol_lines = {"synthetic tracklets with the paper's Table I frame counts"};
    const long frames[] = {64159, 33227, 13587, 3352, 2953};
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> pos(-500, 500), noise(-0.6, 0.6), yaw(-M_PI, M_PI), range(2, 60);
    std::uniform_int_distribution<int> pts(0, 600), len(20, 60);
    std::string jsonl, csv = "tracker,tracklet_token,sample_token,x,y,z,w,l,h,qw,qx,qy,qz\n";
    long token = 0;
    for (int c = 0; c < 5; ++c) {
      long left = frames[c];
      while (left > 0) {
        GtTracklet t;
        t.token = sot::make_token("bench-instance", ++token);
        t.category = x.gt.categories[c];
        t.scene = "scene-" + std::to_string(token % 150);
        t.initial_range = range(rng);
        const int n = static_cast<int>(std::min<long>(left, len(rng)));
        left -= n;
        Eigen::Vector3d p(pos(rng), pos(rng), 1.0);
        const double y = yaw(rng);
        for (int i = 0; i < n; ++i) {
          GtFrame fr;
          fr.sample_token = sot::make_token("bench-sample", token * 100 + i);
          p += Eigen::Vector3d(std::cos(y), std::sin(y), 0.0) * 0.8;
          fr.box = sot::Box::from_yaw(p, {1.9, 4.6, 1.7}, y);
          fr.num_points = pts(rng);
          t.frames.push_back(fr);
          sot::Box pred = sot::Box::from_yaw(p + Eigen::Vector3d(noise(rng), noise(rng), 0.3 * noise(rng)), fr.box.wlh,
                                             y + 0.2 * noise(rng));
          jsonl += sot::contracts::format_record_jsonl({{"Bench", ""}, {}, t.token, fr.sample_token, pred}) + "\n";
          const auto q = sot::to_wxyz(pred.orientation);
          char buf[400];
          std::snprintf(buf, sizeof buf, "Bench,%s,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                        t.token.str().c_str(), fr.sample_token.str().c_str(), pred.center.x(), pred.center.y(),
                        pred.center.z(), pred.wlh.x(), pred.wlh.y(), pred.wlh.z(), q[0], q[1], q[2], q[3]);
          csv += buf;
        }
        x.gt.tracklets.push_back(std::move(t));
      }
    }
    x.dir = (std::filesystem::temp_directory_path() / ("sotbench_bench_eval_" + std::to_string(::getpid()))).string();
    x.jsonl = x.dir + "/bench.jsonl";
    x.csv = x.dir + "/bench.csv";
    sot::write_file_atomically(x.jsonl, jsonl);
    sot::write_file_atomically(x.csv, csv);
    return x;
  }();
  return f;
}

void run(benchmark::State& state, const std::string& file, bool plots) {
  const Fixture& f = fixture();
  const GroundTruthIndex index(f.gt);
  EvalConfig config;
  config.threads = 1;
  ReportOptions options;
  options.plots = plots;
  options.paper_reference = true;
  options.inputs = {file};
  for (auto _ : state) {
    const TrackRecordSet preds = sot::contracts::read_records(file, "Bench");
    const EvalResult result = evaluate(index, {preds}, config);
    const auto files = write_reports(result, f.dir + "/out", options);
    benchmark::DoNotOptimize(files.size());
  }
  state.counters["frames"] = static_cast<double>(index.num_frames());
  state.counters["tracklets"] = static_cast<double>(f.gt.tracklets.size());
  state.SetItemsProcessed(state.iterations() * static_cast<long>(index.num_frames()));
}

void BM_EndToEndJsonl(benchmark::State& state) { run(state, fixture().jsonl, true); }
void BM_EndToEndJsonlNoPlots(benchmark::State& state) { run(state, fixture().jsonl, false); }
void BM_EndToEndCsv(benchmark::State& state) { run(state, fixture().csv, true); }
BENCHMARK(BM_EndToEndJsonl)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_EndToEndJsonlNoPlots)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_EndToEndCsv)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_ParseJsonl(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(sot::contracts::read_records(fixture().jsonl, "Bench").records.size());
  state.SetItemsProcessed(state.iterations() * 117278);
}
BENCHMARK(BM_ParseJsonl)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_EvaluateOnly(benchmark::State& state) {
  const GroundTruthIndex index(fixture().gt);
  const TrackRecordSet preds = sot::contracts::read_records(fixture().jsonl, "Bench");
  EvalConfig config;
  config.threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(evaluate(index, {preds}, config).tables.size());
  state.SetItemsProcessed(state.iterations() * static_cast<long>(index.num_frames()));
}
BENCHMARK(BM_EvaluateOnly)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(5);

// One 1000 x 760 PNG with three curves (the reports write 2 x (1 + categories) of them).
void BM_RenderPlot(benchmark::State& state) {
  std::vector<CurveSeries> series(3);
  for (int s = 0; s < 3; ++s)
    for (int i = 0; i < kNumThresholds; ++i) series[s].curve[i] = 1.0 - i * (0.03 + 0.01 * s);
  for (auto _ : state) benchmark::DoNotOptimize(render_curve_png("Success - Mean", false, series).size());
}
BENCHMARK(BM_RenderPlot)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  std::error_code ec;
  if (fixture_made) std::filesystem::remove_all(fixture().dir, ec);
  return 0;
}

// The external tracker's protocol cost per frame: one `track` round trip (JSON header, float32
// payload, reply parsed and checked) to a Python client that reads the payload and answers the
// reference box, for frames of 1k to 35k points (a full nuScenes scan is ~35k). The client's own
// work is nil, so this is the harness overhead a real model client adds. Needs python3.
#include <cstdio>
#include <fstream>
#include <string>

#include <benchmark/benchmark.h>
#include <unistd.h>

#include "src/trackers/external/external_tracker.hpp"

namespace {

using namespace sot;

const char* kEcho = R"(
import json, sys
I, O = sys.stdin.buffer, sys.stdout.buffer
while True:
    line = I.readline()
    if not line: break
    h = json.loads(line)
    I.read(h.get("payload_bytes", 0))
    t = h["type"]
    if t == "hello": r = {"type": "hello", "protocol": 1}
    elif t == "init": r = {"type": "ready", "seq": h["seq"]}
    elif t == "track": r = {"type": "box", "seq": h["seq"], "center": h["reference"]["center"], "yaw": h["reference"]["yaw"]}
    else: continue
    O.write((json.dumps(r) + "\n").encode()); O.flush()
)";

contracts::Frame frame_with(int n) {
  contracts::Frame f;
  f.sample_token = make_token("bench-external", 1);
  f.points.xyz.resize(3, n);
  for (int i = 0; i < n; ++i) f.points.xyz.col(i) = Eigen::Vector3d(400.0 + 0.01 * i, 1100.0 - 0.02 * i, 0.5);
  f.source.assign(static_cast<std::size_t>(n), contracts::PointSource::raw);
  return f;
}

void BM_TrackRoundTrip(benchmark::State& state) {
  const std::string script = "/tmp/sotbench-bench-external-" + std::to_string(::getpid()) + ".py";
  std::ofstream(script) << kEcho;
  trackers::ExternalParams p;
  p.command = {access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3", script};
  p.point_frame = state.range(1) != 0 ? "reference" : "global";
  const contracts::Frame frame = frame_with(static_cast<int>(state.range(0)));
  const Box box = Box::from_yaw({400, 1100, 0.5}, {2, 4.5, 1.6}, 0.3);
  {
    trackers::ExternalTracker tracker(p);
    tracker.init(frame, {make_token("bench-external-instance", 1), "Car", frame.sample_token, box});
    for (auto _ : state) benchmark::DoNotOptimize(tracker.track(frame, box));
  }
  std::remove(script.c_str());
  state.SetItemsProcessed(state.iterations());
  state.counters["points"] = static_cast<double>(state.range(0));
}
// Wall time: the client runs in another process.
BENCHMARK(BM_TrackRoundTrip)->ArgsProduct({{1000, 10000, 35000}, {0, 1}})->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

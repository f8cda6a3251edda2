// Benchmark of the nuScenes table writer and reader at v1.0-mini and v1.0-trainval scale.
//
// Generates tables with the record counts and realistic contents of the real releases (tokens,
// filenames, quaternions, camera intrinsics, annotation chains), writes them with write_tables
// and measures load_tables (parse + index + resolve) wall time and peak memory. Every write and
// every load runs in a forked child, so the peak RSS (VmHWM) is the load's own; the parent never
// starts TBB. Record order is deliberately unfavourable: sample_data interleaves channels,
// ego_pose is shuffled, annotations are grouped by sample, so links are real hash lookups.
//
//   bench_tables --benchmark_filter=mini                  # seconds
//   SOTBENCH_TABLES_DIR=/tmp/tables bench_tables --benchmark_filter=trainval   # ~2.6 GB, minutes
//
// BM_Tracklets is `sotbench tracklets --split val` without the process around it: open a generated
// dataset (load_tables, then the Dataset's indexes) and build the protocol's tracklets of the val
// split, on the dataset named by SOTBENCH_BENCH_DATAROOT and SOTBENCH_BENCH_VERSION (e.g. the
// trainval-meta preset: data/synth-trainval-meta-seed0 v1.0-synth-trainval-meta); skipped without.
// Without SOTBENCH_TABLES_DIR the tables go to a temporary folder that is removed at exit; with
// it they are kept and reused by the next run.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <random>
#include <string>

#include "datasets/nuscenes/dataset.hpp"
#include "datasets/nuscenes/tables_io.hpp"
#include "datasets/nuscenes/protocol_data.hpp"
#include "datasets/nuscenes/tracklets.hpp"

namespace {

using namespace sot;
using namespace sot::nuscenes;
namespace fs = std::filesystem;

struct Scale {
  const char* name;
  int logs, scenes, samples, sample_data, instances, annotations;
};
constexpr Scale kMini{"mini", 8, 10, 404, 31206, 911, 18538};
constexpr Scale kTrainval{"trainval", 68, 850, 34149, 2631083, 64386, 1166187};

/// Share `index` of `total` split evenly into `parts`.
int share(long long total, long long parts, long long index) {
  return static_cast<int>(total * (index + 1) / parts - total * index / parts);
}

constexpr const char* kChannels[12] = {"CAM_FRONT",   "CAM_FRONT_RIGHT",   "CAM_BACK_RIGHT",    "CAM_BACK",
                                       "CAM_BACK_LEFT", "CAM_FRONT_LEFT", "LIDAR_TOP",         "RADAR_FRONT",
                                       "RADAR_FRONT_LEFT", "RADAR_FRONT_RIGHT", "RADAR_BACK_LEFT", "RADAR_BACK_RIGHT"};
constexpr const char* kCategories[23] = {
    "animal", "human.pedestrian.adult", "human.pedestrian.child", "human.pedestrian.construction_worker",
    "human.pedestrian.personal_mobility", "human.pedestrian.police_officer", "human.pedestrian.stroller",
    "human.pedestrian.wheelchair", "movable_object.barrier", "movable_object.debris",
    "movable_object.pushable_pullable", "movable_object.trafficcone", "static_object.bicycle_rack", "vehicle.bicycle",
    "vehicle.bus.bendy", "vehicle.bus.rigid", "vehicle.car", "vehicle.construction", "vehicle.emergency.ambulance",
    "vehicle.emergency.police", "vehicle.motorcycle", "vehicle.trailer", "vehicle.truck"};

Quat random_quat(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  Quat q{n(rng), n(rng), n(rng), n(rng)};
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& v : q) v /= norm;
  return q;
}
double millis(double v) { return std::round(v * 1000.0) / 1000.0; }  // annotations carry 3 decimals

Tables make_bench_tables(const Scale& n) {
  std::mt19937_64 rng(20240601);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const auto tok = [](const char* space, std::size_t i) { return make_token(space, i); };
  Tables t;
  std::vector<std::string> logfiles;
  const char* locations[4] = {"singapore-onenorth", "boston-seaport", "singapore-queenstown", "singapore-hollandvillage"};
  for (int l = 0; l < n.logs; ++l) {
    char name[64];
    std::snprintf(name, sizeof name, "n%03d-2018-%02d-%02d-%02d-%02d-%02d+0800", l % 2 ? 15 : 8, 5 + l % 5, 1 + l % 28,
                  8 + l % 10, l % 60, (7 * l) % 60);
    logfiles.push_back(name);
    t.log.push_back({tok("log", l), name, l % 2 ? "n015" : "n008", std::string(name + 5, 10), locations[l % 4]});
  }
  for (int c = 0; c < 12; ++c) {
    t.sensor.push_back({tok("sensor", c), kChannels[c], c < 6 ? "camera" : c == 6 ? "lidar" : "radar"});
  }
  for (int i = 0; i < 23; ++i) t.category.push_back({tok("category", i), kCategories[i], "Category description.", i});
  const char* attributes[8] = {"vehicle.moving", "vehicle.stopped", "vehicle.parked", "cycle.with_rider",
                               "cycle.without_rider", "pedestrian.sitting_lying_down", "pedestrian.standing",
                               "pedestrian.moving"};
  for (int i = 0; i < 8; ++i) t.attribute.push_back({tok("attribute", i), attributes[i], "Attribute description."});
  const char* levels[4] = {"v0-40", "v40-60", "v60-80", "v80-100"};
  for (int i = 0; i < 4; ++i) {
    t.visibility.push_back({std::to_string(i + 1), levels[i], "visibility of whole object is in this range"});
  }

  std::int64_t clock = 1526915243012465;
  long long instance_no = 0;
  for (int s = 0; s < n.scenes; ++s) {
    const int log = s * n.logs / n.scenes;
    // One calibration per sensor and scene (10,200 = 850 x 12 in trainval).
    const std::size_t calib0 = t.calibrated_sensor.size();
    for (int c = 0; c < 12; ++c) {
      CalibratedSensor cs;
      cs.token = tok("calibrated_sensor", t.calibrated_sensor.size());
      cs.sensor_token = t.sensor[c].token;
      cs.translation = {uni(rng) * 2, uni(rng) - 0.5, 1.5 + uni(rng) * 0.4};
      cs.rotation = random_quat(rng);
      if (c < 6) {
        Eigen::Matrix3d k = Eigen::Matrix3d::Identity();
        k(0, 0) = k(1, 1) = 1260.0 + uni(rng) * 10;
        k(0, 2) = 800.0 + uni(rng) * 30;
        k(1, 2) = 480.0 + uni(rng) * 30;
        cs.camera_intrinsic = k;
      }
      t.calibrated_sensor.push_back(cs);
    }
    Scene scene;
    scene.token = tok("scene", s);
    char name[32];
    std::snprintf(name, sizeof name, "scene-%04d", s + 1);
    scene.name = name;
    scene.description = "Wait at intersection, peds, parked cars, night, rain";
    scene.log_token = t.log[log].token;
    scene.nbr_samples = share(n.samples, n.scenes, s);
    const std::size_t sample0 = t.sample.size();
    for (int k = 0; k < scene.nbr_samples; ++k) {
      Sample sm;
      sm.token = tok("sample", t.sample.size());
      sm.timestamp = clock + 500000LL * k;
      sm.scene_token = scene.token;
      if (k > 0) sm.prev = tok("sample", t.sample.size() - 1);
      if (k + 1 < scene.nbr_samples) sm.next = tok("sample", t.sample.size() + 1);
      t.sample.push_back(sm);
    }
    scene.first_sample_token = t.sample[sample0].token;
    scene.last_sample_token = t.sample.back().token;
    t.scene.push_back(scene);

    // sample_data: one chain per channel spread over the scene, then interleaved by time.
    const std::size_t sd0 = t.sample_data.size();
    const std::int64_t duration = 500000LL * scene.nbr_samples;
    for (int c = 0; c < 12; ++c) {
      const int m = share(n.sample_data, 12LL * n.scenes, 12LL * s + c);
      const std::size_t chain0 = t.sample_data.size();
      int last_sample = -1;
      for (int j = 0; j < m; ++j) {
        SampleData d;
        d.token = tok("sample_data", t.sample_data.size());
        d.timestamp = clock + duration * j / m + c * 997;
        const int k = std::min(scene.nbr_samples - 1, j * scene.nbr_samples / m);
        d.sample_token = t.sample[sample0 + k].token;
        d.is_key_frame = k != last_sample;
        last_sample = k;
        d.ego_pose_token = d.token;  // as in the real tables
        d.calibrated_sensor_token = t.calibrated_sensor[calib0 + c].token;
        d.fileformat = c < 6 ? "jpg" : "pcd";
        d.width = c < 6 ? 1600 : 0;
        d.height = c < 6 ? 900 : 0;
        d.filename = std::string(d.is_key_frame ? "samples/" : "sweeps/") + kChannels[c] + "/" + logfiles[log] + "__" +
                     kChannels[c] + "__" + std::to_string(d.timestamp) +
                     (c < 6 ? ".jpg" : c == 6 ? ".pcd.bin" : ".pcd");
        if (j > 0) d.prev = tok("sample_data", t.sample_data.size() - 1);
        if (j + 1 < m) d.next = tok("sample_data", t.sample_data.size() + 1);
        t.sample_data.push_back(d);
        EgoPose e;
        e.token = d.token;
        e.timestamp = d.timestamp;
        e.translation = {300 + uni(rng) * 1500, 600 + uni(rng) * 1500, 0.0};
        e.rotation = random_quat(rng);
        t.ego_pose.push_back(e);
      }
      (void)chain0;
    }
    std::stable_sort(t.sample_data.begin() + static_cast<std::ptrdiff_t>(sd0), t.sample_data.end(),
                     [](const SampleData& a, const SampleData& b) { return a.timestamp < b.timestamp; });

    // Instances with annotation chains over consecutive samples, annotations grouped by sample.
    const int instances = share(n.instances, n.scenes, s);
    std::vector<std::vector<SampleAnnotation>> by_sample(static_cast<std::size_t>(scene.nbr_samples));
    for (int i = 0; i < instances; ++i, ++instance_no) {
      Instance inst;
      inst.token = tok("instance", static_cast<std::size_t>(instance_no));
      inst.category_token = t.category[rng() % 23].token;
      const int length = std::min(scene.nbr_samples, share(n.annotations, n.instances, instance_no));
      const int start = static_cast<int>(rng() % static_cast<std::uint64_t>(scene.nbr_samples - length + 1));
      inst.nbr_annotations = length;
      const auto ann_token = [&](int k) { return tok("sample_annotation", static_cast<std::size_t>(instance_no) * 64 + k); };
      inst.first_annotation_token = ann_token(0);
      inst.last_annotation_token = ann_token(length - 1);
      Vec3 centre{300 + uni(rng) * 1500, 600 + uni(rng) * 1500, uni(rng) * 3};
      const Vec3 size{millis(0.5 + uni(rng) * 2.5), millis(0.5 + uni(rng) * 10), millis(1 + uni(rng) * 3)};
      for (int k = 0; k < length; ++k) {
        SampleAnnotation a;
        a.token = ann_token(k);
        a.sample_token = t.sample[sample0 + start + k].token;
        a.instance_token = inst.token;
        a.visibility_token = std::to_string(1 + rng() % 4);
        a.attribute_tokens = {t.attribute[rng() % 8].token};
        for (double& v : centre) v += uni(rng) - 0.5;
        a.translation = {millis(centre[0]), millis(centre[1]), millis(centre[2])};
        a.size = size;
        a.rotation = random_quat(rng);
        a.num_lidar_pts = static_cast<int>(rng() % 400);
        a.num_radar_pts = static_cast<int>(rng() % 8);
        if (k > 0) a.prev = ann_token(k - 1);
        if (k + 1 < length) a.next = ann_token(k + 1);
        by_sample[static_cast<std::size_t>(start + k)].push_back(a);
      }
      t.instance.push_back(inst);
    }
    for (auto& annotations : by_sample) {
      for (SampleAnnotation& a : annotations) t.sample_annotation.push_back(std::move(a));
    }
    clock += duration + 3600LL * 1000000;
  }
  std::shuffle(t.ego_pose.begin(), t.ego_pose.end(), rng);
  return t;
}

// ---- child processes -------------------------------------------------------------------

/// Runs fn in a forked child; fn's doubles come back through a pipe. Aborts on failure.
template <class Fn>
std::vector<double> in_child(std::size_t values, Fn&& fn) {
  int fds[2];
  if (::pipe(fds) != 0) std::abort();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    std::vector<double> out;
    int code = 0;
    try {
      out = fn();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_tables: %s\n", e.what());
      code = 1;
    }
    out.resize(values);
    if (::write(fds[1], out.data(), values * sizeof(double)) != static_cast<ssize_t>(values * sizeof(double))) code = 1;
    ::_exit(code);
  }
  ::close(fds[1]);
  std::vector<double> out(values);
  const ssize_t got = ::read(fds[0], out.data(), values * sizeof(double));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (got != static_cast<ssize_t>(values * sizeof(double)) || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "bench_tables: child failed\n");
    std::exit(1);
  }
  return out;
}

double peak_rss_bytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) * 1024.0;  // kB
  }
  return 0;
}

/// CPU time (user + system) of this process so far [s]: robust to other load on the machine.
double cpu_seconds() {
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  const auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return s(usage.ru_utime) + s(usage.ru_stime);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Dataset {
  std::string root;
  bool temporary = false;
  bool written = false;
  double generate_s = 0, write_s = 0, write_cpu_s = 0, bytes = 0;
};

std::map<std::string, Dataset>& datasets() {
  static auto* d = new std::map<std::string, Dataset>;  // outlives `cleanup` below
  return *d;
}

struct Cleanup {
  ~Cleanup() {
    for (auto& [name, d] : datasets()) {
      std::error_code ec;
      if (d.temporary) fs::remove_all(d.root, ec);
    }
  }
} cleanup;

std::string version_of(const Scale& s) { return std::string("v1.0-") + s.name; }

double folder_bytes(const fs::path& dir) {
  double bytes = 0;
  for (const auto& entry : fs::directory_iterator(dir)) bytes += static_cast<double>(entry.file_size());
  return bytes;
}

/// The tables of a scale on disk: reused if a previous run completed them, else written now.
Dataset& dataset(const Scale& s) {
  Dataset& d = datasets()[s.name];
  if (!d.root.empty()) return d;
  if (const char* dir = std::getenv("SOTBENCH_TABLES_DIR")) {
    d.root = (fs::path(dir) / s.name).string();
  } else {
    d.root = (fs::temp_directory_path() / ("sotbench-bench-tables-" + std::to_string(::getpid()) + "-" + s.name)).string();
    d.temporary = true;
  }
  const fs::path marker = fs::path(d.root) / "complete";
  if (!fs::exists(marker)) {
    const auto r = in_child(3, [&] {
      auto t0 = std::chrono::steady_clock::now();
      const Tables t = make_bench_tables(s);
      const double generate = seconds_since(t0);
      const double cpu0 = cpu_seconds();
      t0 = std::chrono::steady_clock::now();
      write_tables(t, d.root, version_of(s));
      return std::vector<double>{generate, seconds_since(t0), cpu_seconds() - cpu0};
    });
    d.generate_s = r[0];
    d.write_s = r[1];
    d.write_cpu_s = r[2];
    d.written = true;
    std::ofstream(marker) << "written by bench_tables\n";
  }
  d.bytes = folder_bytes(fs::path(d.root) / version_of(s));
  return d;
}

void BM_WriteTables(benchmark::State& state, Scale s) {
  for (auto _ : state) {
    const Dataset& d = dataset(s);
    state.SetIterationTime(d.written ? d.write_s : 0.0);
    state.counters["write_s"] = d.written ? d.write_s : 0.0;
    state.counters["cpu_s"] = d.written ? d.write_cpu_s : 0.0;
    state.counters["generate_s"] = d.generate_s;
    state.counters["reused"] = d.written ? 0 : 1;
    state.counters["GB"] = d.bytes / 1e9;
  }
}

void BM_LoadTables(benchmark::State& state, Scale s) {
  const Dataset& d = dataset(s);
  const int threads = static_cast<int>(state.range(0));
  double peak = 0, load_sum = 0, cpu_sum = 0;
  for (auto _ : state) {
    const auto r = in_child(4, [&] {
      LoadOptions options;
      options.threads = threads;
      const double cpu0 = cpu_seconds();
      const auto t0 = std::chrono::steady_clock::now();
      const Tables t = load_tables(d.root, version_of(s), options);
      const double load = seconds_since(t0);
      if (t.sample_data.size() != static_cast<std::size_t>(s.sample_data) ||
          t.sample_annotation.size() != static_cast<std::size_t>(s.annotations)) {
        throw std::runtime_error("unexpected record counts");
      }
      return std::vector<double>{load, peak_rss_bytes(), static_cast<double>(t.sample_data.size()), cpu_seconds() - cpu0};
    });
    state.SetIterationTime(r[0]);
    load_sum += r[0];
    cpu_sum += r[3];
    peak = std::max(peak, r[1]);
  }
  state.counters["load_s"] = load_sum / static_cast<double>(state.iterations());
  state.counters["cpu_s"] = cpu_sum / static_cast<double>(state.iterations());
  state.counters["peak_rss_GB"] = peak / 1e9;
  state.counters["GB"] = d.bytes / 1e9;
  state.counters["MB/s"] = d.bytes / 1e6 / (load_sum / static_cast<double>(state.iterations()));
}

void BM_Tracklets(benchmark::State& state) {
  const char* root = std::getenv("SOTBENCH_BENCH_DATAROOT");
  const char* version = std::getenv("SOTBENCH_BENCH_VERSION");
  if (root == nullptr || version == nullptr) {
    state.SkipWithError("set SOTBENCH_BENCH_DATAROOT and SOTBENCH_BENCH_VERSION (e.g. the trainval-meta preset)");
    return;
  }
  double peak = 0, wall_sum = 0, cpu_sum = 0, load_sum = 0, frames = 0;
  for (auto _ : state) {
    const auto r = in_child(5, [&] {
      LoadOptions options;
      options.threads = 2;
      const double cpu0 = cpu_seconds();
      const auto t0 = std::chrono::steady_clock::now();
      const sot::nuscenes::Dataset dataset = sot::nuscenes::Dataset::open(root, version, options);
      const double load = seconds_since(t0);
      SceneSelection selection;
      selection.split = "val";
      const TrackletSet set = build_tracklets(dataset, selection, taxonomy().tracking_categories);
      return std::vector<double>{seconds_since(t0), load, peak_rss_bytes(), static_cast<double>(set.fingerprint.total_frames()),
                                 cpu_seconds() - cpu0};
    });
    state.SetIterationTime(r[0]);
    wall_sum += r[0];
    load_sum += r[1];
    peak = std::max(peak, r[2]);
    frames = r[3];
    cpu_sum += r[4];
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["wall_s"] = wall_sum / n;
  state.counters["load_s"] = load_sum / n;
  state.counters["cpu_s"] = cpu_sum / n;
  state.counters["peak_rss_GB"] = peak / 1e9;
  state.counters["val_frames"] = frames;
}

BENCHMARK_CAPTURE(BM_WriteTables, mini, kMini)->Iterations(1)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LoadTables, mini, kMini)->Arg(1)->Arg(2)->Iterations(5)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WriteTables, trainval, kTrainval)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_LoadTables, trainval, kTrainval)->Arg(2)->Iterations(3)->UseManualTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_Tracklets)->Iterations(3)->UseManualTime()->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();

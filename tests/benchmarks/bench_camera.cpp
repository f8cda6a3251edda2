// Camera rendering and the simulated segmentor on a realistic keyframe: the six cameras of the
// real nuScenes rig (tests/data/real-frame/frame.json), agents built from that frame's 69
// annotated boxes (3-4 primitives each, as the generator builds them), about 100 static
// primitives (buildings, poles, trees). Run:
//   bench_camera                      the timings
//   bench_camera --dump=/tmp/cams     writes the six shaded JPEGs and mask overlays (PNG) there instead
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "datasets/nuscenes/protocol_data.hpp"
#include "datasets/synth/camera_view.hpp"
#include "datasets/synth/image_writer.hpp"
#include "datasets/synth/segmentor.hpp"
#include "src/core/transform.hpp"
#include "tests/support/frame_json.hpp"

namespace {

using namespace sot;
using namespace sot::synth;

// The agents' labels index the taxonomy's nuImages classes (car, truck, trailer, bus, construction_vehicle,
// bicycle, motorcycle, pedestrian, traffic_cone, barrier).
const std::string& segmentor_class(int label) { return sot::nuscenes::taxonomy().segmentor_classes.at(static_cast<std::size_t>(label)); }

std::string frame_json_path() {
  std::string here = __FILE__;
  return here.substr(0, here.find_last_of('/')) + "/../data/real-frame/frame.json";
}

Eigen::Matrix4d matrix4(const nlohmann::json& j) { return sot::testing::json_matrix4(j); }

Primitive part(Primitive::Kind kind, const Transform& box2global, const Eigen::Vector3d& offset, const Eigen::Vector3d& half,
               int object, const std::uint8_t bgr[3], bool axle = false) {
  Primitive p;
  p.kind = kind;
  Transform local = Transform::Identity();
  local.translation() = offset;
  if (axle) local.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();  // z along the box's y
  p.pose = box2global * local;
  p.half_extents = half;
  p.object = object;
  std::copy(bgr, bgr + 3, p.color);
  return p;
}

struct Scene {
  std::vector<RenderCamera> cameras;
  WorldSnapshot world;
  std::vector<std::string> classes;          // per agent
  std::vector<Eigen::Vector3d> centres;      // per agent, global
};

// Agents as the generator builds them: vehicles = body + cabin + two axles, two-wheelers = frame +
// two wheels, pedestrians = legs + torso + head, cones and barriers one primitive.
void add_agent(Scene& s, int label, const Transform& box2global, double l, double w, double h) {
  const int id = static_cast<int>(s.classes.size());
  s.classes.push_back(segmentor_class(label));
  s.centres.push_back(box2global.translation());
  static const std::uint8_t paint[][3] = {{40, 40, 180}, {200, 200, 200}, {30, 30, 30}, {20, 140, 220}, {120, 60, 20}};
  const std::uint8_t* body = paint[id % 5];
  const std::uint8_t tyre[3] = {25, 25, 25}, skin[3] = {120, 150, 200}, cloth[3] = {90, 60, 40}, orange[3] = {0, 110, 240};
  auto& P = s.world.primitives;
  const double b = -h / 2;  // bottom of the box
  if (label <= 4) {
    const double r = 0.17 * h;
    P.push_back(part(Primitive::Kind::Cuboid, box2global, {0, 0, b + 0.17 * h + 0.24 * h}, {l / 2, w / 2, 0.24 * h}, id, body));
    P.push_back(part(Primitive::Kind::Cuboid, box2global, {-0.05 * l, 0, b + 0.65 * h + 0.175 * h}, {0.28 * l, 0.45 * w, 0.175 * h}, id, body));
    for (double x : {-0.32 * l, 0.32 * l}) P.push_back(part(Primitive::Kind::Cylinder, box2global, {x, 0, b + r}, {r, r, 0.48 * w}, id, tyre, true));
  } else if (label <= 6) {
    const double r = 0.3 * h;
    P.push_back(part(Primitive::Kind::Cuboid, box2global, {0, 0, b + 0.55 * h}, {0.3 * l, 0.3 * w, 0.25 * h}, id, body));
    for (double x : {-0.33 * l, 0.33 * l}) P.push_back(part(Primitive::Kind::Cylinder, box2global, {x, 0, b + r}, {r, r, 0.1 * w}, id, tyre, true));
  } else if (label == 7) {
    P.push_back(part(Primitive::Kind::Cylinder, box2global, {0, 0, b + 0.24 * h}, {0.3 * w, 0.3 * w, 0.24 * h}, id, cloth));
    P.push_back(part(Primitive::Kind::Cuboid, box2global, {0, 0, b + 0.48 * h + 0.19 * h}, {0.35 * l, 0.45 * w, 0.19 * h}, id, body));
    P.push_back(part(Primitive::Kind::Ellipsoid, box2global, {0, 0, b + 0.87 * h + 0.065 * h}, {0.11, 0.1, 0.065 * h + 0.01}, id, skin));
  } else if (label == 8) {
    P.push_back(part(Primitive::Kind::Cylinder, box2global, {0, 0, 0}, {w / 2, w / 2, h / 2}, id, orange));
  } else {
    P.push_back(part(Primitive::Kind::Cuboid, box2global, {0, 0, 0}, {l / 2, w / 2, h / 2}, id, body));
  }
}

std::uint64_t lcg(std::uint64_t& s) { return s = s * 6364136223846793005ULL + 1442695040888963407ULL; }
double unit(std::uint64_t& s) { return static_cast<double>(lcg(s) >> 11) * 0x1.0p-53; }

void add_static_world(Scene& s) {
  std::uint64_t rng = 12345;
  const std::uint8_t facade[][3] = {{170, 180, 190}, {120, 140, 150}, {90, 110, 160}, {200, 200, 190}};
  const std::uint8_t grey[3] = {110, 110, 110}, bark[3] = {40, 60, 80}, leaf[3] = {50, 120, 60};
  auto add = [&](Primitive::Kind kind, Eigen::Vector3d c, Eigen::Vector3d half, double yaw, const std::uint8_t* col) {
    Primitive p;
    p.kind = kind;
    p.pose = Transform::Identity();
    p.pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    p.pose.translation() = c;
    p.half_extents = half;
    std::copy(col, col + 3, p.color);
    s.world.primitives.push_back(p);
  };
  for (int i = 0; i < 30; ++i) {  // buildings along both sides of the road
    const double side = i % 2 ? 1.0 : -1.0, x = -90.0 + 6.0 * i + 4.0 * unit(rng);
    const Eigen::Vector3d half(4 + 4 * unit(rng), 3 + 4 * unit(rng), 4 + 10 * unit(rng));
    add(Primitive::Kind::Cuboid, {x, side * (22 + half.y() + 6 * unit(rng)), half.z()}, half, 0.1 * (unit(rng) - 0.5), facade[i % 4]);
  }
  for (int i = 0; i < 30; ++i) {  // poles
    const double side = i % 2 ? 1.0 : -1.0;
    add(Primitive::Kind::Cylinder, {-75.0 + 5.0 * i, side * (12 + 2 * unit(rng)), 3.5}, {0.12, 0.12, 3.5}, 0.0, grey);
  }
  for (int i = 0; i < 20; ++i) {  // trees: trunk and crown
    const double side = i % 2 ? 1.0 : -1.0, x = -70.0 + 7.0 * i + 3 * unit(rng), y = side * (15 + 4 * unit(rng));
    add(Primitive::Kind::Cylinder, {x, y, 1.5}, {0.2, 0.2, 1.5}, 0.0, bark);
    add(Primitive::Kind::Ellipsoid, {x, y, 4.5}, {2.0 + unit(rng), 2.0 + unit(rng), 1.8}, 0.0, leaf);
  }
}

Scene build_scene(int max_agents) {
  const nlohmann::json j = sot::testing::read_frame_json(frame_json_path());
  Scene s;
  // The ego frame stands in for the global frame (ego2global = identity); the ground is z = 0.
  for (const auto& name : sot::nuscenes::taxonomy().camera_channels) {
    const auto& c = j["cameras"][name];
    RenderCamera cam;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) cam.intrinsic(r, k) = c["cam2img"][r][k].get<double>();
    cam.cam2global = from_matrix(matrix4(c["cam2ego"]));
    cam.width = c["width"].get<int>();
    cam.height = c["height"].get<int>();
    s.cameras.push_back(cam);
  }
  const Transform lidar2ego = from_matrix(matrix4(j["lidar"]["lidar2ego"]));
  for (const auto& inst : j["instances"]) {
    if (static_cast<int>(s.classes.size()) >= max_agents) break;
    const int label = inst["bbox_label"].get<int>();
    if (label < 0) continue;
    const auto& b = inst["bbox_3d"];
    Transform box2lidar = Transform::Identity();
    box2lidar.linear() = Eigen::AngleAxisd(b[6].get<double>(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    box2lidar.translation() = Eigen::Vector3d(b[0].get<double>(), b[1].get<double>(), b[2].get<double>());
    add_agent(s, label, lidar2ego * box2lidar, b[3].get<double>(), b[4].get<double>(), b[5].get<double>());
  }
  add_static_world(s);
  s.world.ground_z = 0.0;
  return s;
}

std::vector<ViewObject> view_objects(const Scene& s, const RenderCamera& cam) {
  std::vector<ViewObject> out;
  for (std::size_t i = 0; i < s.classes.size(); ++i)
    out.push_back({s.classes[i], (s.centres[i] - cam.cam2global.translation()).norm()});
  return out;
}

const Scene& scene(int agents) {
  static std::map<int, Scene> cache;
  auto it = cache.find(agents);
  if (it == cache.end()) it = cache.emplace(agents, build_scene(agents)).first;
  return it->second;
}

void render_six(benchmark::State& state, bool appearance) {
  const Scene& s = scene(static_cast<int>(state.range(0)));
  const int n = static_cast<int>(s.classes.size());
  std::vector<RenderedView> views(6);
  RenderOptions opt;
  opt.appearance = appearance;
  for (auto _ : state) {
    for (int c = 0; c < 6; ++c) render_view_into(s.cameras[c], s.world, n, opt, views[c]);
    benchmark::DoNotOptimize(views[5].object.data);
  }
  state.counters["agents"] = n;
  state.counters["primitives"] = static_cast<double>(s.world.primitives.size());
}

void BM_RenderSixCamerasMasksOnly(benchmark::State& state) { render_six(state, false); }
void BM_RenderSixCamerasWithAppearance(benchmark::State& state) { render_six(state, true); }

void BM_SegmentorSixCameras(benchmark::State& state) {
  const Scene& s = scene(static_cast<int>(state.range(0)));
  const int n = static_cast<int>(s.classes.size());
  RenderOptions opt;
  opt.appearance = false;
  std::vector<RenderedView> views;
  for (int c = 0; c < 6; ++c) views.push_back(render_view(s.cameras[c], s.world, n, opt));
  std::uint64_t seed = 0;
  double instances = 0;
  for (auto _ : state) {
    for (int c = 0; c < 6; ++c) {
      const auto mf = simulate_segmentor(views[c], view_objects(s, s.cameras[c]), SegmentorParams{}, seed * 6 + c);
      instances += static_cast<double>(mf.instances.size());
    }
    ++seed;
  }
  state.counters["masks_per_keyframe"] = instances / static_cast<double>(state.iterations());
}

// The figure of the keyframe budget: render (masks only) and segment all six cameras.
void BM_KeyframeSixCameraMasks(benchmark::State& state) {
  const Scene& s = scene(static_cast<int>(state.range(0)));
  const int n = static_cast<int>(s.classes.size());
  RenderOptions opt;
  opt.appearance = false;
  std::vector<RenderedView> views(6);
  std::uint64_t seed = 0;
  for (auto _ : state) {
    for (int c = 0; c < 6; ++c) {
      render_view_into(s.cameras[c], s.world, n, opt, views[c]);
      auto mf = simulate_segmentor(views[c], view_objects(s, s.cameras[c]), SegmentorParams{}, seed * 6 + c);
      benchmark::DoNotOptimize(mf.instances.data());
    }
    ++seed;
  }
}

// Worst case of the segmentor: one agent filling most of a 1600x900 image (a bus beside the ego).
void BM_SegmentorImageFillingAgent(benchmark::State& state) {
  RenderedView v;
  v.object = cv::Mat1i(900, 1600, -1);
  v.depth = cv::Mat1f(900, 1600, 0.0f);
  const cv::Rect r(100, 80, 1400, 760);
  v.object(r) = 0;
  v.depth(r) = 3.0f;
  v.visible_pixels = {r.area()};
  v.unoccluded_pixels = {r.area()};
  v.visible_box = {r};
  const std::vector<ViewObject> objects = {{"bus", 4.0}};
  std::uint64_t seed = 0;
  for (auto _ : state) {
    auto mf = simulate_segmentor(v, objects, SegmentorParams{}, seed++);
    benchmark::DoNotOptimize(mf.instances.data());
  }
}

void BM_MaskStringsSixCameras(benchmark::State& state) {
  const Scene& s = scene(static_cast<int>(state.range(0)));
  const int n = static_cast<int>(s.classes.size());
  RenderOptions opt;
  opt.appearance = false;
  std::vector<masks::MaskFile> files;
  for (int c = 0; c < 6; ++c)
    files.push_back(simulate_segmentor(render_view(s.cameras[c], s.world, n, opt), view_objects(s, s.cameras[c]), SegmentorParams{}, c));
  for (auto _ : state) {
    std::size_t bytes = 0;
    for (const auto& f : files)
      for (const auto& inst : f.instances) bytes += masks::to_coco_string(inst.rle).size();
    benchmark::DoNotOptimize(bytes);
  }
}

void BM_JpegSixCameras(benchmark::State& state) {
  const Scene& s = scene(static_cast<int>(state.range(0)));
  const int n = static_cast<int>(s.classes.size());
  std::vector<RenderedView> views;
  for (int c = 0; c < 6; ++c) views.push_back(render_view(s.cameras[c], s.world, n));
  for (auto _ : state) {
    for (const auto& v : views) {
      std::vector<std::uint8_t> bytes;
      cv::imencode(".jpg", shade_view(v), bytes, {cv::IMWRITE_JPEG_QUALITY, 90});
      benchmark::DoNotOptimize(bytes.data());
    }
  }
}

BENCHMARK(BM_RenderSixCamerasMasksOnly)->Arg(40)->Arg(69)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderSixCamerasWithAppearance)->Arg(40)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SegmentorSixCameras)->Arg(40)->Arg(69)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KeyframeSixCameraMasks)->Arg(40)->Arg(69)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SegmentorImageFillingAgent)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MaskStringsSixCameras)->Arg(40)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_JpegSixCameras)->Arg(40)->Unit(benchmark::kMillisecond);

void dump(const std::string& dir) {
  const Scene& s = scene(69);
  const int n = static_cast<int>(s.classes.size());
  const auto& names = sot::nuscenes::taxonomy().camera_channels;
  for (std::size_t c = 0; c < names.size(); ++c) {
    const RenderedView v = render_view(s.cameras[c], s.world, n);
    const auto mf = simulate_segmentor(v, view_objects(s, s.cameras[c]), SegmentorParams{}, static_cast<std::uint64_t>(c));
    const cv::Mat3b image = shade_view(v);
    write_image(dir + "/" + names[c] + ".jpg", image);
    write_image(dir + "/" + names[c] + "_masks.png", draw_overlay(image, mf));
  }
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--dump=", 7) == 0) {
      dump(argv[i] + 7);
      return 0;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

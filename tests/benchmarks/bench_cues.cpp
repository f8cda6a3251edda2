// Speed of the MVCP virtual-cue generator on one core: the real keyframe of tests/data/real-frame
// (34,688 points, six 1600x900 cameras) with oracle masks from its boxes, lambda 120, masks decoded
// from their COCO RLE strings inside the timed loop; and the cue cache (hit) against generation. Arguments: masks kept per camera (10: 40 masks
// in all, the load of the figure in src/cues/README.md; 100: all 79), association index (nearest, median, front, robust).
#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "datasets/nuscenes/dataset.hpp"
#include "datasets/nuscenes/tables_io.hpp"
#include "src/cues/cache.hpp"
#include "src/cues/keyframe_cues.hpp"
#include "src/masks/mask_source.hpp"
#include "src/cues/generator.hpp"
#include "src/masks/oracle_masks.hpp"
#include "tests/support/real_frame_dataset.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

struct EncodedMask {
  std::string label, counts;
  float score;
};

struct Input {
  sot::contracts::Frame frame;
  std::vector<std::vector<EncodedMask>> masks;  // per camera, COCO strings
};

const Input& real_frame_input() {
  static const Input input = [] {
    sot::testing::ScratchDir dir("bench-cues");
    const auto t = sot::testing::real_frame_tables();
    sot::nuscenes::write_tables(t, dir.str(), "v1.0-real-frame");
    sot::testing::copy_real_frame_files(dir.str(), t);
    const auto d = sot::nuscenes::Dataset::open(dir.str(), "v1.0-real-frame");
    const auto keyframes = d.keyframes({"scene-0061"});
    Input in;
    in.frame = d.frame(keyframes.at(0).keyframe, true);
    for (const auto& file : sot::masks::oracle_masks(in.frame, sot::cues::oracle_boxes(d, keyframes[0].boxes))) {
      in.masks.emplace_back();
      for (const auto& inst : file.instances) in.masks.back().push_back({inst.label, sot::masks::to_coco_string(inst.rle), inst.score});
    }
    return in;
  }();
  return input;
}

void BM_CuesPerKeyframe(benchmark::State& state) {
  const Input& in = real_frame_input();
  const auto per_camera = static_cast<std::size_t>(state.range(0));
  sot::cues::CueConfig config;
  config.association = sot::cues::association_names().at(static_cast<std::size_t>(state.range(1)));
  std::size_t masks = 0, cues = 0;
  for (auto _ : state) {
    std::vector<sot::masks::MaskFile> files(in.frame.cameras.size());
    masks = 0;
    for (std::size_t c = 0; c < files.size(); ++c) {
      files[c].width = 1600;
      files[c].height = 900;
      for (std::size_t m = 0; m < std::min(per_camera, in.masks[c].size()); ++m) {
        const auto& e = in.masks[c][m];
        files[c].instances.push_back({e.label, e.score, {}, sot::masks::from_coco_string(e.counts, 900, 1600), ""});
        ++masks;
      }
    }
    const auto set = sot::cues::generate_cues(in.frame, files, config);
    cues = set.cues.size();
    benchmark::DoNotOptimize(set.cues.data());
  }
  state.counters["masks"] = static_cast<double>(masks);
  state.counters["cues"] = static_cast<double>(cues);
  state.counters["points"] = static_cast<double>(in.frame.sensor_points.size());
  state.SetLabel(config.association);
}
BENCHMARK(BM_CuesPerKeyframe)
    ->ArgsProduct({{10, 100}, {0, 1, 2, 3}})
    ->Unit(benchmark::kMillisecond);

// The cue cache against generation, per keyframe: the real frame with its 79 oracle masks written
// as mask files (the `files` source, so a hit hashes the six files' bytes as a run does), lambda
// 120. Generated: read and decode the mask files + generate_cues. Hit: the cache key (scan,
// geometry, mask file bytes, config) + read, checksum and decode of the entry. Key: the key alone.
struct CacheInput {
  sot::testing::ScratchDir dir{"bench-cue-cache"};
  sot::contracts::Frame frame;
  sot::masks::MaskSource files;
  sot::cues::CueConfig config;
  std::unique_ptr<sot::cues::CueCache> cache;
};

CacheInput& cache_input() {
  static const std::unique_ptr<CacheInput> in = [] {
    auto owned = std::make_unique<CacheInput>();
    CacheInput& c = *owned;
    const Input& real = real_frame_input();
    c.frame = real.frame;
    std::vector<sot::masks::OracleBox> none;
    for (std::size_t cam = 0; cam < c.frame.cameras.size(); ++cam) {
      sot::masks::MaskFile file;
      file.sample_data_token = c.frame.cameras[cam].sample_data_token.str();
      file.width = 1600;
      file.height = 900;
      for (const auto& e : real.masks[cam]) {
        sot::masks::MaskInstance inst;
        inst.label = e.label;
        inst.score = e.score;
        inst.rle = sot::masks::from_coco_string(e.counts, 900, 1600);
        inst.box_xyxy = sot::masks::box_of(inst.rle);
        file.instances.push_back(std::move(inst));
      }
      c.frame.cameras[cam].mask_path = c.dir.str() + "/masks/" + c.frame.cameras[cam].channel + ".json";
      sot::masks::write_mask_file(c.frame.cameras[cam].mask_path, file);
    }
    c.cache = std::make_unique<sot::cues::CueCache>(c.dir.str() + "/cache");
    c.cache->get_or_generate(c.frame, c.files, none, c.config);
    return owned;
  }();
  return *in;
}

void BM_CuesGeneratedFromMaskFiles(benchmark::State& state) {
  CacheInput& in = cache_input();
  std::size_t cues = 0;
  for (auto _ : state) {
    const auto set = sot::cues::generate_cues(in.frame, sot::masks::load_masks(in.frame, in.files), in.config);
    cues = set.cues.size();
    benchmark::DoNotOptimize(set.cues.data());
  }
  state.counters["cues"] = static_cast<double>(cues);
}
BENCHMARK(BM_CuesGeneratedFromMaskFiles)->Unit(benchmark::kMillisecond);

void BM_CueCacheHit(benchmark::State& state) {
  CacheInput& in = cache_input();
  const std::size_t before = in.cache->stats().hits;
  std::size_t cues = 0;
  for (auto _ : state) {
    const auto set = in.cache->get_or_generate(in.frame, in.files, {}, in.config);
    cues = set.cues.size();
    benchmark::DoNotOptimize(set.cues.data());
  }
  if (in.cache->stats().hits - before != static_cast<std::size_t>(state.iterations())) state.SkipWithError("not every call was a hit");
  state.counters["cues"] = static_cast<double>(cues);
}
BENCHMARK(BM_CueCacheHit)->Unit(benchmark::kMillisecond);

void BM_CueCacheKey(benchmark::State& state) {
  CacheInput& in = cache_input();
  for (auto _ : state) benchmark::DoNotOptimize(sot::cues::cue_cache_key(in.frame, in.files, {}, in.config));
}
BENCHMARK(BM_CueCacheKey)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

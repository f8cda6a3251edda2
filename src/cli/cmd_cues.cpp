// `sotbench cues`: MVCP virtual cues for every keyframe of a selection (src/cues), in parallel,
// with totals and an optional JSON summary (per annotation: raw points and raw plus cues inside
// the box; per run: the share of cues inside 1.2x an annotated box, the association's quality).
#include <map>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "src/contracts/protocol.hpp"
#include "src/app/cache_note.hpp"
#include "src/cli/cli_options.hpp"
#include "src/cli/command.hpp"
#include "src/app/cue_pass.hpp"
#include "src/app/options.hpp"
#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/params.hpp"
#include "src/cues/cache.hpp"
#include "src/cues/generator.hpp"
#include "src/masks/mask_source.hpp"
#include "src/cues/keyframe_cues.hpp"
#include "src/cues/mvp_export.hpp"
#include "src/cues/point_stats.hpp"
#include "src/masks/mask_file.hpp"

namespace {

struct CuesOptions {
  sot::app::DatasetOptions data;  // --dataroot, --version, --split, --scenes, --threads
  std::string masks = "files";
  std::string config_file, resolution, json_out, cache_dir;
  std::optional<int> lambda, strategy;  // absent: the configuration's value
  std::string association, export_format;
  bool print_config = false, cache_given = false;
  sot::cli::VirtualPointsOptions virtual_points;
};

struct KeyframeResult {
  std::size_t masks = 0, masks_with_lidar = 0, cues = 0, cues_in_box = 0;
  bool without_file = false;  ///< virtual points from files: the keyframe had none
  std::vector<std::pair<int, int>> per_box;  ///< raw, raw + cues inside each box
};

KeyframeResult run_keyframe(const sot::contracts::Dataset& d, const sot::contracts::Keyframe& k, const CuesOptions& o,
                            const sot::cues::CueConfig& config, const sot::masks::MaskSource& source, const sot::cues::VirtualPoints& points,
                            sot::cues::CueCache* cache) {
  sot::contracts::Frame f = d.frame(k.keyframe, true);
  const sot::cues::CueSet set = sot::cues::keyframe_cues(f, {&d, k.keyframe}, source, points, config, cache);
  if (o.export_format == "mvp" && !set.without_file)
    sot::cues::write_mvp_file(o.data.dataroot, f, set, sot::contracts::protocol_names().segmentor_classes);
  KeyframeResult r;
  r.without_file = set.without_file;
  r.masks = set.masks.size();
  r.masks_with_lidar = set.masks_with_lidar();
  r.cues = set.cues.size();
  for (const auto& c : set.cues)
    for (const auto& b : k.boxes)
      if (b.box.contains(c.global_xyz, 1.2)) {
        ++r.cues_in_box;
        break;
      }
  for (const auto& p : sot::cues::count_box_points(k, f.points.xyz, set.global_xyz())) r.per_box.emplace_back(p.raw, p.with_cues);
  return r;
}

void run(const CLI::App& sub, const CuesOptions& o) {
  const sot::cues::VirtualPoints points = sot::cli::checked_virtual_points(
      sub, o.virtual_points, {"--masks", "--config", "--lambda", "--strategy", "--association", "--resolution", "--print-config"});
  sot::cues::CueConfig config;
  if (!o.config_file.empty()) config = sot::cues::read_cue_config(sot::params::load(o.config_file), o.config_file);
  sot::cues::CueOverrides overrides;
  overrides.lambda = o.lambda;
  overrides.strategy = o.strategy;
  if (!o.association.empty()) overrides.association = o.association;
  config = sot::cues::with_overrides(config, overrides, "command line");
  if (o.print_config) {
    std::cout << sot::cues::cue_config_schema().describe(config).dump(2) << "\n";
    return;
  }
  if (o.data.dataroot.empty()) throw sot::InputError("", "--dataroot", "is required");
  sot::masks::MaskSource source = sot::masks::MaskSource::parse(o.masks);
  if (!o.export_format.empty() && o.export_format != "mvp")
    throw sot::InputError("", "--export", "expected mvp, got '" + o.export_format + "'");
  const std::vector<sot::app::ReadInput> inputs{{"the dataset", o.data.dataroot}, {"--config", o.config_file}};
  if (!o.json_out.empty()) sot::app::check_output_file("--json", o.json_out, inputs, {sot::app::OutputKind::json, "points_per_annotation_bins"});
  if (o.cache_given) sot::app::check_output_path("--cache", o.cache_dir, inputs);
  if (!o.resolution.empty()) source.set_resolution(o.resolution);
  if (o.export_format == "mvp" && points.from_files() && points.folder.empty())
    throw sot::InputError("", "--export", "mvp would overwrite the files --virtual-points mvp reads (samples/LIDAR_TOP_VIRTUAL/); read them from mvp:DIR");
  std::unique_ptr<sot::cues::CueCache> cache;
  if (o.cache_given) {
    cache = sot::app::naming_option("--cache", [&] { return std::make_unique<sot::cues::CueCache>(o.cache_dir); });
    sot::app::note_other_programs_entries(o.cache_dir, "cue cache");
  }

  const auto d = sot::app::open_dataset(o.data);
  const auto keyframes = sot::app::selected_keyframes(d, o.data);

  std::vector<KeyframeResult> results(keyframes.size());
  const auto start = std::chrono::steady_clock::now();
  sot::app::parallel_keyframes(keyframes.size(), o.data.threads, "cues",
                               [&](std::size_t i) { results[i] = run_keyframe(d, keyframes[i], o, config, source, points, cache.get()); });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  KeyframeResult total;
  std::size_t boxes = 0, sparse_raw = 0, sparse_cues = 0, without_file = 0;
  nlohmann::json annotations = nlohmann::json::array();
  for (std::size_t i = 0; i < keyframes.size(); ++i) {
    const KeyframeResult& r = results[i];
    total.masks += r.masks;
    total.masks_with_lidar += r.masks_with_lidar;
    total.cues += r.cues;
    total.cues_in_box += r.cues_in_box;
    without_file += r.without_file;
    for (std::size_t b = 0; b < keyframes[i].boxes.size(); ++b) {
      const auto& box = keyframes[i].boxes[b];
      ++boxes;
      sparse_raw += r.per_box[b].first < 50;
      sparse_cues += r.per_box[b].second < 50;
      if (!o.json_out.empty())
        annotations.push_back({{"token", box.token.str()}, {"category", box.category}, {"num_lidar_pts_file", box.num_lidar_pts},
                               {"num_lidar_pts", r.per_box[b].first}, {"num_points_with_cues", r.per_box[b].second}});
    }
  }
  // Paper Fig. 1: per tracking category, the share of annotations with < 50, 50-300, > 300 points.
  struct Bins {
    std::size_t n = 0, raw[3] = {0, 0, 0}, cues[3] = {0, 0, 0};
  };
  const auto bin = sot::cues::coarse_bin;
  std::map<std::string, Bins> per_category;
  for (std::size_t i = 0; i < keyframes.size(); ++i)
    for (std::size_t b = 0; b < keyframes[i].boxes.size(); ++b) {
      Bins& bins = per_category[sot::cues::category_of(keyframes[i].boxes[b])];
      ++bins.n;
      ++bins.raw[bin(results[i].per_box[b].first)];
      ++bins.cues[bin(results[i].per_box[b].second)];
    }
  const double in_box = total.cues > 0 ? static_cast<double>(total.cues_in_box) / static_cast<double>(total.cues) : 0.0;
  const auto share = [&](std::size_t n) { return boxes > 0 ? 100.0 * static_cast<double>(n) / static_cast<double>(boxes) : 0.0; };
  std::printf("keyframes %zu, masks %zu (%zu with LiDAR points), cues %zu, cues inside 1.2x a box %.1f%%\n", keyframes.size(),
              total.masks, total.masks_with_lidar, total.cues, 100.0 * in_box);
  if (points.from_files())
    std::printf("virtual points %s: %zu keyframes without a file (no cues)\n", points.name().c_str(), without_file);
  std::printf("annotations %zu: < 50 points raw %.1f%%, raw + cues %.1f%%\n", boxes, share(sparse_raw), share(sparse_cues));
  std::printf("%-12s %8s   %-26s %-26s\n", "category", "boxes", "raw: <50 / 50-300 / >300", "raw + cues: <50 / 50-300 / >300");
  nlohmann::json categories = nlohmann::json::object();
  for (const auto& [cat, bins] : per_category) {
    const auto pct = [&](std::size_t v) { return 100.0 * static_cast<double>(v) / static_cast<double>(bins.n); };
    std::printf("%-12s %8zu   %5.1f%% / %5.1f%% / %5.1f%%      %5.1f%% / %5.1f%% / %5.1f%%\n", cat.c_str(), bins.n, pct(bins.raw[0]),
                pct(bins.raw[1]), pct(bins.raw[2]), pct(bins.cues[0]), pct(bins.cues[1]), pct(bins.cues[2]));
    categories[cat] = {{"annotations", bins.n},
                       {"raw", {bins.raw[0], bins.raw[1], bins.raw[2]}},
                       {"raw_plus_cues", {bins.cues[0], bins.cues[1], bins.cues[2]}}};
  }
  if (cache) {
    const sot::cues::CueCacheStats st = cache->stats();
    std::printf("cache %s: %zu keyframes read, %zu generated (%zu of them replaced a truncated or corrupt entry, %zu could not be stored)\n",
                o.cache_dir.c_str(), st.hits, st.generated, st.rejected, st.store_failures);
  }
  std::printf("time %.2f s (%.2f ms per keyframe)\n", seconds, keyframes.empty() ? 0.0 : 1e3 * seconds / static_cast<double>(keyframes.size()));
  if (!o.json_out.empty()) {
    nlohmann::json j;
    if (points.from_files()) {
      j["virtual_points"] = points.name();
      j["keyframes_without_file"] = without_file;
    } else {
      j["config"] = sot::cues::to_json(config);
      j["masks_source"] = o.masks;
      j["resolution"] = source.resolution_name();  // a resolution, else a mask set's size, else native
    }
    j["keyframes"] = keyframes.size();
    j["masks"] = total.masks;
    j["masks_with_lidar"] = total.masks_with_lidar;
    j["cues"] = total.cues;
    j["cues_inside_box_1_2"] = total.cues_in_box;
    j["points_per_annotation_bins"] = "< 50, 50-300, > 300";
    j["categories"] = std::move(categories);
    j["annotations"] = std::move(annotations);
    sot::write_file_atomically(o.json_out, j.dump(1) + "\n");
    std::cout << "wrote " << o.json_out << "\n";
  }
}

const sot::cli::Command kCues{
    "cues", "Generate MVCP virtual cues for every keyframe of a selection and print totals", [](CLI::App& sub) {
      auto o = std::make_shared<CuesOptions>();
      sot::cli::add_keyframe_options(sub, o->data, false);  // --print-config needs no dataset
      sub.add_option("--masks", o->masks, "mask source: files (masks/CAM_*/*.json), files@WxH (a mask set: the segmentor run at that image size, masks@WxH/CAM_*/*.json), oracle (from the 3D boxes), coco:FILE (COCO results JSON) or png:DIR (instance-id PNGs)")->capture_default_str();
      sub.add_option("--config", o->config_file, "cue configuration JSON (keys: see --print-config)");
      sub.add_option("--lambda", o->lambda, "cues per mask (overrides the configuration)");
      sub.add_option("--strategy", o->strategy, "sampling strategy 1, 2 or 3 (overrides the configuration)");
      sub.add_option("--association", o->association, "depth association: nearest, median, front, robust");
      sub.add_option("--resolution", o->resolution, "masks resized down to WIDTHxHEIGHT (e.g. 800x450) with scaled intrinsics");
      sub.add_option("--cache", o->cache_dir, "cue cache folder: cues stored per keyframe and configuration, read back by later runs")
          ->each([o](const std::string&) { o->cache_given = true; });
      sub.add_option("--json", o->json_out, "write a JSON summary (totals and per annotation counts) to this file");
      sub.add_option("--export", o->export_format,
                     "mvp: also write samples/LIDAR_TOP_VIRTUAL/<scan>.pcd.bin.pkl.npy per keyframe (the MVCTrack release's input)");
      sub.add_flag("--print-config", o->print_config, "print the cue configuration with units and bounds, and exit");
      sot::cli::add_virtual_points_options(sub, o->virtual_points);
      sub.callback([o, &sub] { run(sub, *o); });
    }};

}  // namespace

sot::cli::Command sot::cli::cmd_cues() { return kCues; }

#include "datasets/synth/generator.hpp"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <thread>

#include "datasets/nuscenes/dataset.hpp"
#include "datasets/nuscenes/protocol_data.hpp"
#include "datasets/nuscenes/tables_io.hpp"
#include "datasets/nuscenes/tracklets.hpp"
#include "datasets/synth/record_targets.hpp"
#include "datasets/synth/scene.hpp"
#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/masks/mask_file.hpp"
#include "src/masks/mask_source.hpp"

namespace sot::synth {
namespace {

// Record counts of the real v1.0-trainval (PROTOCOL section 1), the targets of table-only presets.
// (Instances and annotations: the preset's output.target_instances / target_annotations.)
constexpr long kTrainvalSamples = 34149, kTrainvalSampleData = 2631083, kTrainvalLogs = 68, kTrainvalScenes = 850;
constexpr std::int64_t kFirstTimestampUs = 1535000000000000;  // 2018-08-23, scenes 100 s apart

SharedRecords shared_records(bool radars) {
  SharedRecords s;
  auto add_sensor = [&](const std::string& channel, const std::string& modality) {
    nuscenes::Sensor sensor;
    sensor.token = make_token("sotbench-synth/sensor/" + channel, 0);
    sensor.channel = channel;
    sensor.modality = modality;
    s.sensors.sensors.push_back(sensor);
  };
  add_sensor("LIDAR_TOP", "lidar");
  for (const auto& c : nuscenes::taxonomy().camera_channels) add_sensor(c, "camera");
  if (radars) {
    for (const char* r : {"RADAR_FRONT", "RADAR_FRONT_LEFT", "RADAR_FRONT_RIGHT", "RADAR_BACK_LEFT", "RADAR_BACK_RIGHT"}) add_sensor(r, "radar");
  }
  const auto& tax = nuscenes::taxonomy();
  for (std::size_t i = 0; i < tax.nuscenes_categories.size(); ++i)
    s.category_token[tax.nuscenes_categories[i]] = make_token("sotbench-synth/category/" + tax.nuscenes_categories[i], 0);
  for (const auto& a : tax.attributes) s.attribute_token[a] = make_token("sotbench-synth/attribute/" + a, 0);
  return s;
}

std::vector<std::string> scene_names(const GeneratorConfig& c) {
  const auto& splits = nuscenes::official_splits();
  std::vector<std::string> names = splits.at(c.output.scene_names == "train_track" ? "train_track" : "val");
  if (c.output.scene_names == "trainval") {
    const auto& train = splits.at("train");
    names.insert(names.end(), train.begin(), train.end());
    std::sort(names.begin(), names.end());
  }
  if (static_cast<int>(names.size()) < c.output.scenes)
    throw InputError("", "output.scenes",
                     std::to_string(c.output.scenes) + " scenes asked but the official '" + c.output.scene_names + "' list has " +
                         std::to_string(names.size()) + " names");
  names.resize(static_cast<std::size_t>(c.output.scenes));
  return names;
}

// 0.1%-scaling sensitivity of the real frame's 69 boxes (tests/synth/box_fit_test.cpp, RealFrameSlack).
constexpr double kRealShrinkShare = 0.0030, kRealGrowShare = 0.0030;

std::string megabytes(std::uintmax_t bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f MB", static_cast<double>(bytes) / 1e6);
  return b;
}

std::string percent(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f%%", 100.0 * v);
  return b;
}

}  // namespace

GenerationResult generate_dataset(const GeneratorConfig& config, const GenerationOptions& options) {
  const auto wall0 = std::chrono::steady_clock::now();
  if (options.dataroot.empty()) throw InputError("", "--out", "no output folder given");
  const bool tables_only = config.output.tables_only;
  const SharedRecords shared = shared_records(tables_only);
  const std::vector<std::string> names = scene_names(config);
  const int n = config.output.scenes;
  const TokenSpace tokens(config.preset, options.seed);

  // Logs: as many as the real data has for this many scenes (68 for 850), scenes in blocks.
  nuscenes::Tables tables;
  const int num_logs = std::max(1, static_cast<int>(std::lround(n * double(kTrainvalLogs) / kTrainvalScenes)));
  for (int l = 0; l < num_logs; ++l) {
    nuscenes::Log log;
    log.token = tokens("log", static_cast<std::uint64_t>(l), 0);
    char name[96];
    std::snprintf(name, sizeof name, "synth-%s-%llu-log%02d", config.preset.c_str(), static_cast<unsigned long long>(options.seed), l);
    log.logfile = name;
    log.vehicle = "synthetic-ego";
    log.date_captured = "2018-08-23";
    log.location = "synthetic-city";
    tables.log.push_back(log);
  }
  // Keyframes per scene (table-only trainval: the real total of 34,149 samples) and extra sweeps
  // so that sample_data matches the real 2,631,083 records.
  std::vector<SceneJob> jobs(static_cast<std::size_t>(n));
  const bool match = tables_only && config.output.match_trainval_counts && n == kTrainvalScenes;
  for (int i = 0; i < n; ++i) {
    SceneJob& j = jobs[static_cast<std::size_t>(i)];
    j.index = i;
    j.name = names[static_cast<std::size_t>(i)];
    const int l = static_cast<int>(static_cast<long>(i) * num_logs / n);
    j.log_token = tables.log[static_cast<std::size_t>(l)].token;
    j.logfile = tables.log[static_cast<std::size_t>(l)].logfile;
    j.keyframes = config.output.keyframes_per_scene;
    if (match) j.keyframes = 40 + (i < kTrainvalSamples - 40 * kTrainvalScenes ? 1 : 0);
    j.start_us = kFirstTimestampUs + static_cast<std::int64_t>(i) * 100000000;
  }
  if (match) {
    long base = 0;
    for (const auto& j : jobs) {
      const long k = j.keyframes;
      base += (k + 9 * (k - 1)) + 6 * (k + 5 * (k - 1));
      for (int r = 0; r < 5; ++r) base += k + 6 * (k / 2) + 5 * ((k - 1) / 2);
    }
    const long extra = kTrainvalSampleData - base;
    for (int i = 0; i < n && extra > 0; ++i) jobs[static_cast<std::size_t>(i)].extra_lidar_sweeps = static_cast<int>(extra / n + (i < extra % n ? 1 : 0));
  }

  // Scenes in parallel; each is seeded from (seed, scene index), so thread count does not matter.
  const int threads = options.threads > 0 ? options.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<SceneResult> results(jobs.size());
  const SceneGenerator generator(config, options, shared);
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(0, n, 1, [&](int i) { results[static_cast<std::size_t>(i)] = generator.run(jobs[static_cast<std::size_t>(i)]); });
  });
  // Exact instance / annotation counts (table-only presets): seeded per scene, after all scenes.
  if (config.output.target_instances > 0 || config.output.target_annotations > 0)
    reduce_to_targets(results, config.output.target_instances, config.output.target_annotations, options.seed);

  GenerationResult result;
  result.dataroot = options.dataroot;
  result.version = config.version();
  result.preset = config.preset;
  result.seed = options.seed;
  result.threads = threads;
  tables.sensor = shared.sensors.sensors;
  const auto& tax = nuscenes::taxonomy();
  for (std::size_t i = 0; i < tax.nuscenes_categories.size(); ++i) {
    nuscenes::Category c;
    c.name = tax.nuscenes_categories[i];
    c.token = shared.category_token.at(c.name);
    c.description = "nuScenes category " + c.name + " (generated dataset)";
    c.index = static_cast<int>(i);
    tables.category.push_back(c);
  }
  for (const auto& a : tax.attributes) tables.attribute.push_back({shared.attribute_token.at(a), a, "nuScenes attribute " + a});
  const char* levels[] = {"v0-40", "v40-60", "v60-80", "v80-100"};
  const char* ranges[] = {"0 and 40%", "40 and 60%", "60 and 80%", "80 and 100%"};
  for (int v = 0; v < 4; ++v)
    tables.visibility.push_back({std::to_string(v + 1), levels[v],
                                 std::string("visibility of whole object is between ") + ranges[v] + " (rendered visible fraction over the six cameras)"});
  if (!tables_only && config.output.masks) {
    const RigCamera& camera = nuscenes_rig().cameras.front();  // every camera of the rig has this size
    for (const std::string& size : config.output.segmentor_sizes) {
      int width = 0, height = 0;
      masks::parse_resolution(size, width, height, "output.segmentor_sizes");
      result.mask_sets.push_back({size, width == camera.width && height == camera.height ? "masks" : masks::mask_set_folder(width, height), {}});
    }
  }
  for (auto& r : results) {
    for (std::size_t s = 0; s < r.mask_sets.size() && s < result.mask_sets.size(); ++s) result.mask_sets[s].stats.merge(r.mask_sets[s]);
    auto append = [](auto& dst, auto& src) { dst.insert(dst.end(), std::make_move_iterator(src.begin()), std::make_move_iterator(src.end())); };
    append(tables.scene, r.tables.scene);
    append(tables.sample, r.tables.sample);
    append(tables.sample_data, r.tables.sample_data);
    append(tables.ego_pose, r.tables.ego_pose);
    append(tables.calibrated_sensor, r.tables.calibrated_sensor);
    append(tables.instance, r.tables.instance);
    append(tables.sample_annotation, r.tables.sample_annotation);
    result.scan.merge(r.scan);
    result.box_scaling.merge(r.box_scaling);
    result.times.merge(r.times);
  }
  results.clear();
  nuscenes::resolve_links(tables);
  {
    const auto t0 = std::chrono::steady_clock::now();
    nuscenes::write_tables(tables, options.dataroot, result.version);
    // The official devkit also loads map.json (it links each log to a map); there is no map image.
    nlohmann::json map = nlohmann::json::array();
    nlohmann::json log_tokens = nlohmann::json::array();
    for (const auto& l : tables.log) log_tokens.push_back(l.token.str());
    map.push_back({{"category", "semantic_prior"}, {"token", make_token("sotbench-synth/map/" + config.preset, options.seed).str()},
                   {"filename", ""}, {"log_tokens", log_tokens}});
    write_file_atomically(options.dataroot + "/" + result.version + "/map.json", map.dump(1) + "\n");
    result.times.write_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }

  // Annotation statistics (after any trimming) and the protocol fingerprint on the val split.
  for (const auto& a : tables.sample_annotation) {
    const std::string& cat = tables.category[static_cast<std::size_t>(tables.instance[static_cast<std::size_t>(a.instance_index)].category_index)].name;
    ++result.annotations.per_category[cat];
    if (cat == "vehicle.car") {
      ++result.annotations.car;
      result.annotations.car_below_50 += a.num_lidar_pts < 50;
      result.annotations.car_above_300 += a.num_lidar_pts > 300;
      result.annotations.car_zero += a.num_lidar_pts == 0;
    }
  }
  result.annotations.samples = static_cast<long>(tables.sample.size());
  result.records = {tables.log.size(), tables.scene.size(), tables.sample.size(), tables.sample_data.size(),
                    tables.ego_pose.size(), tables.calibrated_sensor.size(), tables.sensor.size(), tables.instance.size(),
                    tables.sample_annotation.size(), tables.category.size()};
  const nuscenes::Dataset dataset(options.dataroot, result.version, std::move(tables));
  const contracts::TrackletSet tracklets = nuscenes::build_tracklets(dataset, {"val", {}});
  result.fingerprint_text = tracklets.fingerprint.to_text();
  if (options.extra_report) result.extra = options.extra_report(dataset, tracklets);
  for (const auto& name : tracklets.fingerprint.category_order) {
    const auto it = tracklets.fingerprint.per_category.find(name);
    const nuscenes::CategoryCount c = it == tracklets.fingerprint.per_category.end() ? nuscenes::CategoryCount{} : it->second;
    result.fingerprint_json[name] = {{"tracklets", c.tracklets}, {"frames", c.frames}};
  }
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  write_file_atomically(options.dataroot + "/generation_report.json", result.to_json().dump(1) + "\n");
  if (!result.extra.empty()) write_file_atomically(options.dataroot + "/generation_report.md", result.to_markdown());
  return result;
}

nlohmann::json GenerationResult::to_json() const {
  nlohmann::json j;
  j["preset"] = preset;
  j["seed"] = seed;
  j["version"] = version;
  j["records"] = {{"log", records.log}, {"scene", records.scene}, {"sample", records.sample}, {"sample_data", records.sample_data},
                  {"ego_pose", records.ego_pose}, {"calibrated_sensor", records.calibrated_sensor}, {"sensor", records.sensor},
                  {"instance", records.instance}, {"sample_annotation", records.sample_annotation}, {"category", records.category}};
  if (scan.scans > 0) {
    j["lidar"] = {{"scans", scan.scans},
                  {"points_per_scan", double(scan.points) / double(scan.scans)},
                  {"min_points_per_ring", scan.min_points_per_ring},
                  {"max_points_per_ring", scan.max_points_per_ring},
                  {"share_within_1m", scan.near_share()},
                  {"median_horizontal_range_m", scan.horizontal_range_quantile(0.5)},
                  {"q90_horizontal_range_m", scan.horizontal_range_quantile(0.9)},
                  {"share_beyond_50m", scan.beyond_50m_share()},
                  {"mean_intensity", scan.mean_intensity()},
                  {"real_scan", {{"points_per_scan", 34688}, {"share_within_1m", 0.2315}, {"median_horizontal_range_m", 6.44},
                                 {"q90_horizontal_range_m", 28.98}, {"share_beyond_50m", 0.0301}, {"mean_intensity", 19.85}}}};
  }
  // Over every scene's car annotations, from the tables' num_lidar_pts; the published shares and
  // their bands are in the fidelity table (src/app/fidelity.hpp).
  j["car_annotations"] = {{"count", annotations.car},
                          {"share_below_50_points", annotations.car_below_50_share()},
                          {"share_above_300_points", annotations.car_above_300_share()},
                          {"share_zero_points", annotations.car ? double(annotations.car_zero) / double(annotations.car) : 0.0}};
  if (box_scaling.inside > 0)
    j["box_scaling"] = {{"points_in_boxes", box_scaling.inside},
                        {"share_leaving_at_0.999", box_scaling.shrink_share()},
                        {"share_entering_at_1.001", box_scaling.grow_share()},
                        {"real_scan", {{"share_leaving_at_0.999", kRealShrinkShare}, {"share_entering_at_1.001", kRealGrowShare}}}};
  j["annotations_per_category"] = annotations.per_category;
  j["fingerprint_val"] = fingerprint_json;
  for (const ReportSection& section : extra) j[section.key] = section.json;
  const double kf = static_cast<double>(std::max(1L, times.keyframes));
  if (!mask_sets.empty()) {
    nlohmann::json sets = nlohmann::json::array();
    for (const MaskSet& m : mask_sets)
      sets.push_back({{"size", m.size},
                      {"folder", m.folder},
                      {"files", m.stats.files},
                      {"masks", m.stats.masks},
                      {"bytes", m.stats.bytes},
                      {"masks_per_label", m.stats.masks_per_label},
                      {"masks_per_keyframe", double(m.stats.masks) / kf},
                      // The cameras' own size segments the render the visibility and the JPEGs need
                      // anyway (render 0); a smaller size renders its own masks-only view.
                      {"per_keyframe_ms", {{"render", m.stats.render_ms / kf}, {"segment", m.stats.segment_ms / kf}}}});
    j["mask_sets"] = sets;
  }
  j["timing"] = {{"wall_seconds", wall_seconds}, {"threads", threads}, {"keyframes", times.keyframes},
                 {"per_keyframe_ms", {{"world", times.world_ms / kf}, {"scan", times.scan_ms / kf}, {"count", times.count_ms / kf},
                                      {"render", times.render_ms / kf}, {"segment", times.segment_ms / kf}, {"jpeg", times.jpeg_ms / kf},
                                      {"write", times.write_ms / kf}}}};
  return j;
}

std::string GenerationResult::to_markdown() const {
  std::ostringstream o;
  o << "# Generation report: " << version << " (preset " << preset << ", seed " << seed << ")\n\n"
    << "The JSON of every figure, with the LiDAR, annotation and timing figures: generation_report.json "
       "(datasets/synth/README.md).\n";
  for (const ReportSection& section : extra) o << "\n" << section.text;
  return o.str();
}

std::string GenerationResult::to_text() const {
  std::ostringstream o;
  char line[512];
  o << "generated " << dataroot << "/" << version << " (preset " << preset << ", seed " << seed << ")\n";
  std::snprintf(line, sizeof line, "records: %zu logs, %zu scenes, %zu samples, %zu sample_data, %zu ego_pose, %zu calibrated_sensor, %zu instances, %zu annotations\n",
                records.log, records.scene, records.sample, records.sample_data, records.ego_pose, records.calibrated_sensor,
                records.instance, records.sample_annotation);
  o << line;
  if (scan.scans > 0) {
    std::snprintf(line, sizeof line,
                  "LiDAR over %ld scans [real scan]: %.0f points/scan [34688], %d..%d per ring [1084], within 1 m %s [23.1%%], "
                  "median horizontal range %.1f m [6.4], 90%% quantile %.1f m [29.0], beyond 50 m %s [3.0%%], mean intensity %.1f [19.9]\n",
                  scan.scans, double(scan.points) / double(scan.scans), scan.min_points_per_ring, scan.max_points_per_ring,
                  percent(scan.near_share()).c_str(), scan.horizontal_range_quantile(0.5), scan.horizontal_range_quantile(0.9),
                  percent(scan.beyond_50m_share()).c_str(), scan.mean_intensity());
    o << line;
  }
  std::snprintf(line, sizeof line, "car annotations (every scene; the fidelity table compares them with nuScenes): %ld; < 50 points %s, > 300 points %s\n",
                annotations.car, percent(annotations.car_below_50_share()).c_str(), percent(annotations.car_above_300_share()).c_str());
  o << line;
  if (box_scaling.inside > 0) {
    std::snprintf(line, sizeof line,
                  "box slack: of %ld points in annotation boxes, %s leave when every box is scaled by 0.999 [real scan %s], %s enter at "
                  "1.001 [%s]\n",
                  box_scaling.inside, percent(box_scaling.shrink_share()).c_str(), percent(kRealShrinkShare).c_str(),
                  percent(box_scaling.grow_share()).c_str(), percent(kRealGrowShare).c_str());
    o << line;
  }
  o << "annotations per sample:";
  const double ns = static_cast<double>(std::max(1L, annotations.samples));
  long total = 0;
  for (const auto& [cat, count] : annotations.per_category) total += count;
  std::snprintf(line, sizeof line, " %.1f in all;", double(total) / ns);
  o << line;
  for (const auto& [cat, count] : annotations.per_category) {
    std::snprintf(line, sizeof line, " %s %.2f", cat.c_str(), double(count) / ns);
    o << line;
  }
  o << "\nprotocol fingerprint:\n" << fingerprint_text;
  for (const ReportSection& section : extra) o << section.text;
  const double kf = static_cast<double>(std::max(1L, times.keyframes));
  std::snprintf(line, sizeof line,
                "time: %.1f s wall on %d threads; per keyframe (one core): scan %.1f ms, points in boxes %.1f ms, render %.1f ms, "
                "masks %.1f ms, jpeg %.1f ms, file writes %.1f ms; world %.1f ms per scene\n",
                wall_seconds, threads, times.scan_ms / kf, times.count_ms / kf, times.render_ms / kf, times.segment_ms / kf,
                times.jpeg_ms / kf, times.write_ms / kf, times.world_ms / static_cast<double>(std::max<std::size_t>(1, records.scene)));
  o << line;
  for (const MaskSet& m : mask_sets) {
    const auto car = m.stats.masks_per_label.find("car");
    char render[64] = "render shared";
    if (m.folder != "masks") std::snprintf(render, sizeof render, "render %.1f ms", m.stats.render_ms / kf);
    std::snprintf(line, sizeof line,
                  "mask set %s (%s/): %ld files, %ld masks (%.1f per keyframe, car %.1f), %s; per keyframe (one core): %s, segmentor %.1f ms\n",
                  m.size.c_str(), m.folder.c_str(), m.stats.files, m.stats.masks, double(m.stats.masks) / kf,
                  car == m.stats.masks_per_label.end() ? 0.0 : double(car->second) / kf, megabytes(m.stats.bytes).c_str(), render,
                  m.stats.segment_ms / kf);
    o << line;
  }
  return o.str();
}

}  // namespace sot::synth

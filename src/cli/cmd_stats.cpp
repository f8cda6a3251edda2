// `sotbench stats`: the paper's Fig. 1 on any dataset: per tracking category the histogram of
// points per annotation (recounted from the scan with the devkit's points-in-box rule), raw and,
// with --cues, raw plus virtual cues; printed as a table, drawn as a PNG, written as JSON.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "src/cli/cli_options.hpp"
#include "src/cli/command.hpp"
#include "src/app/cue_pass.hpp"
#include "src/app/options.hpp"
#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/core/params.hpp"
#include "src/cues/point_stats_plot.hpp"

namespace {

struct StatsOptions {
  sot::app::DatasetOptions data;  // --dataroot, --version, --split, --scenes, --threads
  std::string cues, masks = "files", png, json;
  bool png_given = false, json_given = false;
  sot::cues::VirtualPoints points;  // --virtual-points (files: the cues are counted from them)
};

nlohmann::json bins_json(const sot::cues::PointHistogram& h, bool with_cues) {
  nlohmann::json j = {{"annotations", h.annotations}, {"raw", h.raw}, {"raw_fine", h.raw_fine}};
  if (with_cues) {
    j["raw_plus_cues"] = h.with_cues;
    j["raw_plus_cues_fine"] = h.with_cues_fine;
  }
  return j;
}

void run(const StatsOptions& o) {
  // Output files are checked before any work (src/app/options.hpp).
  const std::vector<sot::app::ReadInput> inputs{{"the dataset", o.data.dataroot}, {"--cues", o.cues == "default" ? "" : o.cues}};
  if (o.png_given) sot::app::check_output_file("--png", o.png, inputs, {sot::app::OutputKind::png, ""});
  if (o.json_given) sot::app::check_output_file("--json", o.json, inputs, {sot::app::OutputKind::json, "count_rule"});
  std::optional<sot::cues::CueConfig> config;
  if (!o.cues.empty())
    config = o.cues == "default" ? sot::cues::CueConfig{} : sot::cues::read_cue_config(sot::params::load(o.cues), o.cues);
  if (o.points.from_files()) config = sot::cues::CueConfig{};  // counted, not generated: the settings are unused
  const sot::masks::MaskSource source = sot::masks::MaskSource::parse(o.masks);
  const auto d = sot::app::open_dataset(o.data);
  const auto keyframes = sot::app::selected_keyframes(d, o.data);
  const sot::app::CuePassResult pass = sot::app::run_cue_pass(d, keyframes, config, source, o.points, o.data.threads, "stats");
  const bool with_cues = config.has_value();

  std::map<std::string, sot::cues::PointHistogram> by_category = sot::cues::histograms_by_category(keyframes, pass.box_points);
  sot::cues::PointHistogram all;
  std::size_t recount_differs = 0;
  long long sum_file = 0, sum_recount = 0;
  for (std::size_t i = 0; i < keyframes.size(); ++i)
    for (std::size_t b = 0; b < keyframes[i].boxes.size(); ++b) {
      const sot::cues::BoxPoints& p = pass.box_points[i][b];
      all.add(p);
      recount_differs += p.raw != keyframes[i].boxes[b].num_lidar_pts;
      sum_file += keyframes[i].boxes[b].num_lidar_pts;
      sum_recount += p.raw;
    }

  std::printf("keyframes %zu, annotations %zu; points recounted from the scans (devkit rule): %zu annotations differ from the "
              "table's num_lidar_pts\n", keyframes.size(), all.annotations, recount_differs);
  if (o.points.from_files())
    std::printf("cues: %zu (virtual points %s; %zu keyframes without a file)\n", pass.quality.cues, o.points.name().c_str(), pass.without_file);
  else if (with_cues)
    std::printf("cues: masks %zu (%zu with LiDAR points), cues %zu (masks %s, association %s, lambda %d, strategy %d)\n", pass.masks,
                pass.masks_with_lidar, pass.quality.cues, source.name().c_str(), config->association.c_str(),
                config->lambda, config->strategy);
  const auto pct = [](std::size_t v, std::size_t n) { return n > 0 ? 100.0 * static_cast<double>(v) / static_cast<double>(n) : 0.0; };
  std::printf("%-12s %8s   %-28s%s\n", "category", "boxes", "raw: <50 / 50-300 / >300", with_cues ? "   raw + cues: <50 / 50-300 / >300" : "");
  auto row = [&](const std::string& name, const sot::cues::PointHistogram& h) {
    std::printf("%-12s %8zu   %5.1f%% / %5.1f%% / %5.1f%%", name.c_str(), h.annotations, pct(h.raw[0], h.annotations),
                pct(h.raw[1], h.annotations), pct(h.raw[2], h.annotations));
    if (with_cues)
      std::printf("        %5.1f%% / %5.1f%% / %5.1f%%", pct(h.with_cues[0], h.annotations), pct(h.with_cues[1], h.annotations),
                  pct(h.with_cues[2], h.annotations));
    std::printf("\n");
  };
  for (const auto& [name, h] : by_category) row(name, h);
  row("all", all);
  // The finer histogram of all annotations.
  std::printf("all annotations per fine bin (points: raw%s):", with_cues ? " / raw + cues" : "");
  for (std::size_t b = 0; b < sot::cues::kFineBinLower.size(); ++b) {
    std::printf(" %s: %.1f%%", sot::cues::fine_bin_name(b).c_str(), pct(all.raw_fine[b], all.annotations));
    if (with_cues) std::printf(" / %.1f%%", pct(all.with_cues_fine[b], all.annotations));
  }
  std::printf("\n");

  if (!o.png.empty()) {
    const std::string title = "points per annotation, " + o.data.version + (!with_cues ? "" : o.points.from_files() ? ", cues: " + o.points.name() : ", cues: " + source.name() + " masks");
    sot::write_file_atomically(o.png, sot::cues::render_points_histogram_png(by_category, with_cues, title));
    std::cout << "wrote " << o.png << "\n";
  }
  if (!o.json.empty()) {
    nlohmann::json j;
    j["version"] = o.data.version;
    j["keyframes"] = keyframes.size();
    j["count_rule"] = "num_lidar_pts: scan points recounted in each box with the devkit's points-in-box rule (|x| <= l/2, "
                      "|y| <= w/2, |z| <= h/2 in the box frame); num_lidar_pts_file: the table's field";
    j["num_lidar_pts_file_sum"] = sum_file;
    j["num_lidar_pts_sum"] = sum_recount;
    j["annotations_whose_recount_differs_from_the_file"] = recount_differs;
    j["bins"] = sot::cues::kCoarseBinNames;
    nlohmann::json fine = nlohmann::json::array();
    for (std::size_t b = 0; b < sot::cues::kFineBinLower.size(); ++b) fine.push_back(sot::cues::fine_bin_name(b));
    j["fine_bins"] = fine;
    if (o.points.from_files()) {
      j["cues"] = {{"virtual_points", o.points.name()}, {"keyframes_without_file", pass.without_file}, {"cues", pass.quality.cues}};
    } else if (with_cues) {
      j["cues"] = {{"config", sot::cues::to_json(*config)}, {"masks_source", source.name()}, {"masks", pass.masks},
                   {"masks_with_lidar", pass.masks_with_lidar}, {"cues", pass.quality.cues}};
    }
    nlohmann::json categories = nlohmann::json::object();
    for (const auto& [name, h] : by_category) categories[name] = bins_json(h, with_cues);
    j["categories"] = std::move(categories);
    j["all"] = bins_json(all, with_cues);
    sot::write_file_atomically(o.json, j.dump(1) + "\n");
    std::cout << "wrote " << o.json << "\n";
  }
}

const sot::cli::Command kStats{
    "stats", "Points per annotation per category, raw and with virtual cues (the paper's Fig. 1): table, PNG, JSON",
    [](CLI::App& sub) {
      auto o = std::make_shared<StatsOptions>();
      sot::cli::add_keyframe_options(sub, o->data);
      sub.add_option("--cues", o->cues, "also count raw + cues, with this cue configuration JSON ('default': the defaults)");
      sub.add_option("--masks", o->masks, "mask source of the cues: files, files@WxH, oracle, coco:FILE or png:DIR")->capture_default_str();
      sub.add_option("--png", o->png, "write the histograms as a PNG (Fig. 1 style)");
      sub.add_option("--json", o->json, "write the histograms as JSON");
      auto points = std::make_shared<sot::cli::VirtualPointsOptions>();
      sot::cli::add_virtual_points_options(sub, *points);
      sub.callback([o, points, &sub] {
        o->points = sot::cli::checked_virtual_points(sub, *points, {"--cues", "--masks"});
        o->png_given = sub.count("--png") > 0;
        o->json_given = sub.count("--json") > 0;
        run(*o);
      });
    }};

}  // namespace

sot::cli::Command sot::cli::cmd_stats() { return kStats; }

// `sotbench cue-quality`: how well each depth association puts the virtual cues on their own
// object, on data whose masks name the annotation they show (the generator's mask files, oracle
// masks): per mask source and association, the share of cues inside 1.2x their own object's box,
// inside 1.2x any box, behind / in front of their box along the camera ray (with the median
// distance), or off it (src/cues/association_quality.hpp).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include <optional>

#include <nlohmann/json.hpp>

#include "src/cli/cli_options.hpp"
#include "src/cli/command.hpp"
#include "src/app/cue_pass.hpp"
#include "src/app/options.hpp"
#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/core/params.hpp"

namespace {

struct QualityOptions {
  sot::app::DatasetOptions data;  // --dataroot, --version, --split, --scenes, --threads
  std::string config_file, json;
  std::vector<std::string> masks = {"files", "oracle"}, associations;
  bool json_given = false;
  sot::cues::VirtualPoints points;  // --virtual-points: files add one row (their cues name no object: no own box)
};

void run(const QualityOptions& o) {
  if (o.json_given) sot::app::check_output_file("--json", o.json, {{"the dataset", o.data.dataroot}, {"--config", o.config_file}},
                                                 {sot::app::OutputKind::json, "definitions"});
  sot::cues::CueConfig base;
  if (!o.config_file.empty()) base = sot::cues::read_cue_config(sot::params::load(o.config_file), o.config_file);
  std::vector<sot::masks::MaskSource> sources;
  for (const std::string& m : o.masks) {
    sources.push_back(sot::masks::MaskSource::parse(m));
    if (const std::string problem = sot::cues::own_box_problem(sources.back()); !problem.empty()) throw sot::InputError("", "--masks", problem);
  }
  const std::vector<std::string> associations = o.associations.empty() ? sot::cues::association_names() : o.associations;
  std::vector<sot::cues::CueConfig> configs;
  for (const std::string& a : associations) {
    nlohmann::json j = sot::cues::to_json(base);
    j["association"] = a;
    configs.push_back(sot::cues::read_cue_config(j, "--associations"));
  }
  const auto d = sot::app::open_dataset(o.data);
  const auto keyframes = sot::app::selected_keyframes(d, o.data);

  // Virtual points read from files say no mask, so no cue has an own box: the share in any box is
  // what is measured. Read first, so that a bad file stops the command before any row is printed.
  std::optional<sot::app::CuePassResult> files;
  if (o.points.from_files())
    files = sot::app::run_cue_pass(d, keyframes, sot::cues::CueConfig{}, sot::masks::MaskSource{}, o.points, o.data.threads, "");
  const auto share = [](std::size_t v, std::size_t n) { return n > 0 ? static_cast<double>(v) / static_cast<double>(n) : 0.0; };
  nlohmann::json rows = nlohmann::json::array();
  std::printf("%-7s %-8s %9s %9s %12s %11s %9s %9s %9s %12s %12s\n", "masks", "assoc", "cues", "own box", "in own 1.2x",
              "in any 1.2x", "behind", "in front", "off", "behind med", "front med");
  for (const sot::masks::MaskSource& source : sources)
    for (const sot::cues::CueConfig& config : configs) {
      const sot::app::CuePassResult pass = sot::app::run_cue_pass(d, keyframes, config, source, sot::cues::VirtualPoints{}, o.data.threads, "");
      const sot::cues::AssociationQuality& q = pass.quality;
      const std::size_t own = q.with_own_box();
      if (own == 0 && q.cues > 0)  // mask files written by a segmentor that names no annotation
        std::fprintf(stderr, "cue-quality: warning: masks %s: none of the %zu cues comes from a mask naming an annotation of its keyframe: "
                             "the own-box columns measure nothing\n", source.name().c_str(), q.cues);
      using sot::cues::CueFit;
      const double behind_median = sot::cues::median_of(q.behind_m), front_median = sot::cues::median_of(q.in_front_m);
      std::printf("%-7s %-8s %9zu %8.1f%% %11.1f%% %10.1f%% %8.1f%% %8.1f%% %8.1f%% %10.2f m %10.2f m\n", source.name().c_str(),
                  config.association.c_str(), q.cues, 100 * share(own, q.cues), 100 * share(q.count(CueFit::inside), own),
                  100 * share(q.in_any_box, q.cues), 100 * share(q.count(CueFit::behind), own), 100 * share(q.count(CueFit::in_front), own),
                  100 * share(q.count(CueFit::off), own), behind_median, front_median);
      rows.push_back({{"masks", source.name()},
                      {"association", config.association},
                      {"cues", q.cues},
                      {"cues_with_own_box", own},
                      {"inside_own_box_1_2", q.count(CueFit::inside)},
                      {"behind_own_box", q.count(CueFit::behind)},
                      {"in_front_of_own_box", q.count(CueFit::in_front)},
                      {"off_own_box", q.count(CueFit::off)},
                      {"inside_any_box_1_2", q.in_any_box},
                      {"share_inside_own_box_1_2", share(q.count(CueFit::inside), own)},
                      {"share_inside_any_box_1_2", share(q.in_any_box, q.cues)},
                      {"median_behind_m", behind_median},
                      {"median_in_front_m", front_median}});
    }
  if (files) {
    const sot::cues::AssociationQuality& q = files->quality;
    std::printf("%-7s %-8s %9zu %9s %12s %10.1f%% %9s %9s %9s %12s %12s\n", o.points.name().c_str(), "-", q.cues, "-", "-",
                100 * share(q.in_any_box, q.cues), "-", "-", "-", "-", "-");
    rows.push_back({{"virtual_points", o.points.name()},
                    {"keyframes_without_file", files->without_file},
                    {"cues", q.cues},
                    {"inside_any_box_1_2", q.in_any_box},
                    {"share_inside_any_box_1_2", share(q.in_any_box, q.cues)}});
  }
  std::printf("own box: share of cues whose mask names an annotation of the keyframe; the next four columns are shares of those\n");
  if (o.json_given) {
    nlohmann::json j;
    j["version"] = o.data.version;
    j["keyframes"] = keyframes.size();
    j["config"] = sot::cues::to_json(base);
    j["definitions"] = "inside: in the own object's box enlarged 1.2x (devkit points-in-box rule); behind / in_front: the camera "
                       "ray through the cue crosses that enlarged box and the cue lies beyond its far side / before its near "
                       "side (median_*_m: the distance along the ray); off: the ray misses it; shares of cues_with_own_box, "
                       "except share_inside_any_box_1_2 (of all cues)";
    j["rows"] = std::move(rows);
    sot::write_file_atomically(o.json, j.dump(1) + "\n");
    std::cout << "wrote " << o.json << "\n";
  }
}

const sot::cli::Command kCueQuality{
    "cue-quality", "Per mask source and depth association: the share of cues on their own object's box, behind it, off it",
    [](CLI::App& sub) {
      auto o = std::make_shared<QualityOptions>();
      sot::cli::add_keyframe_options(sub, o->data);
      sub.add_option("--config", o->config_file, "base cue configuration JSON (its association is replaced)");
      sub.add_option("--masks", o->masks, "mask sources, each files, files@WxH or oracle (the files must name their annotations)")
          ->capture_default_str();
      sub.add_option("--associations", o->associations, "associations to measure (default: all: nearest median front robust)");
      sub.add_option("--json", o->json, "write the table as JSON");
      auto points = std::make_shared<sot::cli::VirtualPointsOptions>();
      sot::cli::add_virtual_points_options(sub, *points);
      sub.callback([o, points, &sub] {
        o->points = sot::cli::checked_virtual_points(sub, *points, {});
        o->json_given = sub.count("--json") > 0;
        run(*o);
      });
    }};

}  // namespace

sot::cli::Command sot::cli::cmd_cue_quality() { return kCueQuality; }

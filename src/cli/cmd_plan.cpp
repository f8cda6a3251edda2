// `sotbench plan`: what experiment configs would run, read by the runner's own config reader (so a
// config `sotbench run` refuses is refused here with the same message): the selection, the runs
// (tracker x the variants it runs with), the files the trackers read and which are missing, and
// with --frames the tracklet frames of the selection and the work (frames x runs); and with --train,
// what training configs would make, read by the training's own reader (libtorch builds). Scripts
// read it instead of re-deriving a config (scripts/reproduce.sh).
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <tuple>

#include <nlohmann/json.hpp>

#include "src/cli/cli_options.hpp"
#include "src/cli/command.hpp"
#include "src/app/dataset_options.hpp"
#include "src/app/options.hpp"
#include "src/app/run_evaluation.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/params.hpp"
#include "src/runner/experiment_config.hpp"
#include "src/trackers/registry.hpp"
#if SOTBENCH_HAVE_TORCH
#include "src/training/train.hpp"
#endif

namespace {

struct PlanOptions {
  std::vector<std::string> configs, trainings;
  std::string dataroot, version, lines;
  int threads = 0;
  bool frames = false;
};

const std::set<std::string> kLineKeys = {"run_count", "tracklets", "frames", "work", "files", "missing_files"};
const std::set<std::string> kTrainLineKeys = {"dataroot", "out", "weights"};

nlohmann::json plan_of(const std::string& file, const PlanOptions& o,
                       std::map<std::tuple<std::string, std::string, std::string, std::vector<std::string>, std::vector<std::string>>,
                                std::pair<long, long>>& counted) {
  sot::runner::ExperimentConfig config = sot::runner::read_experiment_config(sot::params::load(file), file);
  if (!o.dataroot.empty()) config.dataroot = o.dataroot;
  if (!o.version.empty()) config.version = o.version;
  nlohmann::json j;
  j["config"] = file;
  j["dataset"] = {{"dataroot", config.dataroot}, {"version", config.version}};
  j["split"] = config.scenes.empty() ? config.split : "custom";
  j["scenes"] = config.scenes;
  const std::vector<std::string> categories = sot::app::expanded_categories(config.categories);
  j["categories"] = categories;
  nlohmann::json runs = nlohmann::json::array(), files = nlohmann::json::array(), missing = nlohmann::json::array();
  for (const sot::runner::TrackerRun& t : config.trackers) {
    for (const sot::runner::CueVariant& v : config.variants)
      if (t.runs_with(v.label)) runs.push_back({{"tracker", t.label}, {"name", t.name}, {"variant", v.label}});
    for (const auto& [key, path] : sot::trackers::registry().at(t.name).named_files(t.params)) {
      if (path.empty()) continue;
      std::error_code ec;
      const bool exists = std::filesystem::exists(path, ec);
      files.push_back({{"tracker", t.label}, {"key", key}, {"path", path}, {"exists", exists}});
      if (!exists && std::find(missing.begin(), missing.end(), path) == missing.end()) missing.push_back(path);
    }
  }
  j["runs"] = std::move(runs);
  j["run_count"] = config.run_count();
  j["files"] = std::move(files);
  j["missing_files"] = std::move(missing);
  if (o.frames) {
    if (config.dataroot.empty()) throw sot::InputError(file, "dataset.dataroot", "not given (set it or pass --dataroot)");
    const auto key = std::make_tuple(config.dataroot, config.version, config.split, config.scenes, categories);
    auto it = counted.find(key);
    if (it == counted.end()) {
      const sot::app::LoadedTracklets loaded = sot::app::load_tracklets(sot::app::dataset_options_of(config, o.threads, file));
      it = counted.emplace(key, std::make_pair(static_cast<long>(loaded.set.tracklets.size()), loaded.set.fingerprint.total_frames())).first;
    }
    j["tracklets"] = it->second.first;
    j["frames"] = it->second.second;
    j["work"] = it->second.second * static_cast<long>(config.run_count());
  }
  return j;
}

/// What a training config makes: its data and its out folder, and whether the weights are there.
nlohmann::json training_plan_of(const std::string& file) {
#if SOTBENCH_HAVE_TORCH
  const sot::training::TrainConfig config = sot::training::read_train_config(sot::params::load(file), file);
  const std::string weights = (std::filesystem::path(config.out) / "weights.pt").string();
  std::error_code ec;
  return {{"config", file},
          {"model", config.model},
          {"dataset", {{"dataroot", config.data.dataroot}, {"version", config.data.version}, {"split", config.data.split}}},
          {"cues", config.cues.enabled},
          {"out", config.out},
          {"weights", weights},
          {"weights_exist", std::filesystem::exists(weights, ec)}};
#else
  throw sot::InputError(file, "--train", sot::trackers::learned_trackers_status());
#endif
}

void run(const PlanOptions& o) {
  sot::trackers::register_builtin_trackers();
  if (o.configs.empty() && o.trainings.empty())
    throw sot::InputError("", "plan", "nothing to plan: give --config (experiment configs) or --train (training configs)");
  if (!o.lines.empty()) {
    const bool experiment_key = kLineKeys.count(o.lines) > 0, train_key = kTrainLineKeys.count(o.lines) > 0;
    if (!experiment_key && !train_key)
      throw sot::InputError("", "--lines", "unknown key " + sot::quote_for_error(o.lines) +
                                               " (run_count, tracklets, frames, work, files, missing_files; with --train: dataroot, out, weights)");
    if (experiment_key && o.configs.empty())
      throw sot::InputError("", "--lines", o.lines + " is a key of experiment configs, and no --config is given");
    if (train_key && (o.trainings.empty() || !o.configs.empty()))
      throw sot::InputError("", "--lines", o.lines + " is a key of training configs: give --train without --config");
    if ((o.lines == "tracklets" || o.lines == "frames" || o.lines == "work") && !o.frames)
      throw sot::InputError("", "--lines", o.lines + " needs --frames (the dataset is read for it)");
  }
  std::map<std::tuple<std::string, std::string, std::string, std::vector<std::string>, std::vector<std::string>>, std::pair<long, long>> counted;
  nlohmann::json plans = nlohmann::json::array(), trainings = nlohmann::json::array();
  for (const std::string& file : o.configs) plans.push_back(plan_of(file, o, counted));
  for (const std::string& file : o.trainings) trainings.push_back(training_plan_of(file));
  if (o.lines.empty()) {
    nlohmann::json out = nlohmann::json::object();
    if (!o.configs.empty()) out["configs"] = plans;
    if (!o.trainings.empty()) out["trainings"] = trainings;
    std::cout << out.dump(2) << "\n";
    return;
  }
  if (kTrainLineKeys.count(o.lines)) {  // one value per training config
    for (const nlohmann::json& t : trainings)
      std::cout << (o.lines == "dataroot" ? t.at("dataset").at("dataroot") : t.at(o.lines)).get<std::string>() << "\n";
    return;
  }
  // One value per line: a number per config, or each file (missing_files: each once).
  std::set<std::string> seen;
  for (const nlohmann::json& p : plans) {
    const nlohmann::json& v = p.at(o.lines);
    if (o.lines == "files") {
      for (const auto& f : v) std::cout << f.at("path").get<std::string>() << "\n";
    } else if (v.is_array()) {
      for (const auto& f : v)
        if (seen.insert(f.get<std::string>()).second) std::cout << f.get<std::string>() << "\n";
    } else {
      std::cout << v.dump() << "\n";
    }
  }
}

const sot::cli::Command kPlan{
    "plan", "What experiment configs would run: selection, runs, the files the trackers read (missing ones), with --frames the work",
    [](CLI::App& sub) {
      auto o = std::make_shared<PlanOptions>();
      sub.add_option("--config", o->configs, "experiment configs (configs/experiments/NAME.json; several allowed)");
      sub.add_option("--train", o->trainings,
                     "training configs (configs/train/NAME.json; several allowed): their data, out folder and weights (libtorch builds)");
      sot::cli::add_dataset_override_options(sub, o->dataroot, o->version, "each config's dataset");
      sub.add_flag("--frames", o->frames, "also read the dataset: tracklets, tracklet frames and work (frames x runs) of each config");
      sub.add_option("--lines", o->lines,
                     "print one value per line instead of the JSON: run_count, tracklets, frames or work (one per config), files or "
                     "missing_files (each file); with --train alone: dataroot, out or weights (one per training config)");
      sot::cli::add_threads_option(sub, o->threads, "threads of the dataset's loading");
      sub.callback([o] { run(*o); });
    }};

}  // namespace

sot::cli::Command sot::cli::cmd_plan() { return kPlan; }

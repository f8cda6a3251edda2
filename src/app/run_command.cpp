#include "src/app/run_command.hpp"

#include <filesystem>
#include <iostream>
#include <utility>

#include "src/app/cache_note.hpp"
#include "src/app/options.hpp"
#include "src/app/run_evaluation.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/params.hpp"
#include "src/cues/cache.hpp"
#include "src/runner/experiment_config.hpp"
#include "src/runner/run_experiment.hpp"
#include "src/trackers/registry.hpp"

namespace sot::app {
namespace {

// `--masks SRC`: every cue variant that reads the dataset's mask files reads SRC instead (real
// nuScenes has no mask files: a segmentor's COCO results or PNG instance images take their place);
// its resolution stays, oracle variants stay. run.json records the source as run.
void replace_mask_files(runner::ExperimentConfig& config, const std::string& text, const std::string& file) {
  const masks::MaskSource source = masks::MaskSource::parse(text, "--masks");
  std::size_t replaced = 0;
  for (runner::CueVariant& v : config.variants) {
    if (!v.cues || v.masks.kind != masks::MaskSource::Kind::files) continue;
    const int width = v.masks.width, height = v.masks.height;
    v.masks = source;
    v.masks.width = width;
    v.masks.height = height;
    ++replaced;
  }
  if (replaced == 0)
    throw InputError(file, "--masks", "no cue variant of the config reads the mask files (masks \"files\"): nothing to replace");
}

// A mask resolution beyond the dataset's smallest camera image is refused before any tracking (the
// cue generator refuses it per frame, which would make every cue tracklet a failure).
void check_resolutions(const runner::ExperimentConfig& config, const nuscenes::Dataset& d, const std::string& file) {
  int width = 0, height = 0;
  for (const auto& sd : d.tables().sample_data)
    if (sd.width > 0 && (width == 0 || sd.width * sd.height < width * height)) width = sd.width, height = sd.height;
  for (std::size_t i = 0; i < config.variants.size(); ++i) {
    const auto& m = config.variants[i].masks;
    if (width > 0 && (m.width > width || m.height > height))
      throw InputError(file, "variants[" + std::to_string(i) + "].resolution",
                            config.variants[i].resolution + " is larger than the dataset's smallest camera image, " +
                                std::to_string(width) + "x" + std::to_string(height) + " (masks are scaled down, never up)");
  }
}

}  // namespace

RunResult run_command(const RunRequest& o) {
  trackers::register_builtin_trackers();
  // Everything given is checked before the (long) loading.
  runner::RunOptions options;
  options.shard = runner::Shard::parse(o.shard);
  runner::ExperimentConfig config =
      runner::read_experiment_config(o.config_json ? *o.config_json : params::load(o.config), o.config);
  if (!o.dataroot.empty()) config.dataroot = o.dataroot;
  if (!o.version.empty()) config.version = o.version;
  if (o.masks_given) replace_mask_files(config, o.masks, o.config);
  (void)eval_settings_of(config, o.paper, o.config);  // the paper names, before loading
  if (config.dataroot.empty()) throw InputError(o.config, "dataset.dataroot", "not given (set it or pass --dataroot)");
  const std::string out = o.out.empty() ? config.output : o.out;
  // No output (the run folder, the caches) inside what the run reads.
  std::vector<ReadInput> inputs{{"the dataset", config.dataroot}};
  if (!o.config_json) inputs.push_back({"--config", o.config});
  for (std::size_t i = 0; i < config.trackers.size(); ++i)
    for (const auto& [key, path] : trackers::registry().at(config.trackers[i].name).named_files(config.trackers[i].params))
      inputs.push_back({"trackers[" + std::to_string(i) + "].params." + key, path});
  check_output_path("--out", out, inputs);
  // A cache outlives runs; the run folder holds one run only (and must be new or empty).
  for (const auto& [option, folder] : {std::pair<const char*, const std::string*>{"--cue-cache", &o.cue_cache}, {"--track-cache", &o.track_cache}}) {
    if (folder->empty()) continue;
    check_output_path(option, *folder, inputs);
    if (is_inside(*folder, out))
      throw InputError("", option, quote_for_error(*folder) + " is inside --out " + quote_for_error(out) +
                                            ": a cache outlives the run, so keep it beside the run folder");
  }
  for (std::size_t i = 0; i < config.trackers.size(); ++i)  // files the trackers write (external's stderr_log)
    for (const auto& [key, path] : trackers::registry().at(config.trackers[i].name).named_outputs(config.trackers[i].params))
      if (!path.empty()) check_output_file("trackers[" + std::to_string(i) + "].params." + key, path, inputs);
  options.threads = o.threads;
  options.resume = o.resume;
  options.strict = o.strict;
  options.cue_cache = o.cue_cache;
  if (!o.cue_cache.empty()) {
    naming_option("--cue-cache", [&] { (void)cues::CueCache(o.cue_cache); });  // a file there: the error now, not after loading
    note_other_programs_entries(o.cue_cache, "cue cache");
  }
  if (o.track_cache_given) {
    options.track_cache = o.track_cache;
    naming_option("--track-cache", [&] { (void)runner::TrackCache(o.track_cache); });  // empty, a file, unwritable: the error now
    note_other_programs_entries(o.track_cache, "track cache");
  }
  if (o.progress || o.after_tracklet) {
    runner::RunOptions::ProgressFn print = o.progress ? make_progress_printer() : runner::RunOptions::ProgressFn();
    options.progress = [print, after = o.after_tracklet](const runner::Progress& p) {
      if (print) print(p);
      if (after) after();
    };
  }

  const LoadedTracklets loaded = load_tracklets(dataset_options_of(config, o.threads, o.config));
  check_resolutions(config, loaded.dataset, o.config);
  if (loaded.set.tracklets.empty())  // before the run folder: nothing to run leaves nothing behind
    throw InputError(o.config, config.scenes.empty() ? "split" : "scenes",
                          "the selection (split " + quote_for_error(config.scenes.empty() ? config.split : "custom") +
                              ", categories " + (config.categories.empty() ? std::string("all") : quote_for_error(config.categories.front()) +
                              (config.categories.size() > 1 ? " ..." : "")) + ") has no tracklet in " + config.dataroot);
  runner::check_trackers_build(config);  // before the run folder: a tracker that cannot be built leaves nothing behind
  const auto fingerprint = fingerprint_lines_of(loaded.set);
  runner::prepare_run_folder(out, runner::run_header(runner::to_json(config), fingerprint,
                                                                loaded.set.tracklets.size(), options.shard,
                                                                runner::input_hashes(config)),
                                  o.resume);
  const runner::RunOutcome outcome = runner::run_experiment(loaded.dataset, loaded.set, config, out, options);
  std::cout << "run: " << outcome.tracklets.size() << " tracklets (" << outcome.resumed << " finished earlier), " << outcome.frames
            << " frames, " << config.run_count() << " run(s) (" << config.trackers.size() << " tracker(s), " << config.variants.size()
            << " variant(s)), "
            << outcome.files.failures.size() << " failed tracklet x run(s), " << outcome.seconds << " s; frames made "
            << outcome.cache_misses << ", reused " << outcome.cache_hits << "\n";
  if (const auto& c = outcome.track_cache)
    std::cerr << "track cache " << o.track_cache << ": " << c->hits << " of " << (c->hits + c->stored + c->uncacheable)
              << " tracklet x run(s) read from the cache, " << c->stored << " computed and stored (" << c->rejected
              << " corrupt entries replaced), " << c->uncacheable << " not cacheable, " << c->store_failures
              << " could not be stored (" << out << "/track_cache.json)\n";
  if (options.shard.count > 1) {
    std::cout << "shard " << options.shard.text() << ": wrote " << outcome.files.predictions << " and " << outcome.files.failures_file
              << "; combine the shards with: sotbench merge DIR... --out DIR\n";
    return {out, false, outcome.tracklets.size(), outcome.files.failures.size(), outcome.frames, outcome.seconds};
  }
  evaluate_run_folder(out, config, loaded, outcome.files, o.paper, o.threads);
  return {out, true, outcome.tracklets.size(), outcome.files.failures.size(), outcome.frames, outcome.seconds};
}

}  // namespace sot::app


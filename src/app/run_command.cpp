#include "src/app/run_command.hpp"

#include <filesystem>
#include <iostream>
#include <optional>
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
#include "src/runner/track_cache.hpp"
#include "src/trackers/registry.hpp"

namespace sot::app {
namespace {

// `--masks SRC`: every cue variant that reads the dataset's mask files reads SRC instead (real
// nuScenes has no mask files: a segmentor's COCO results or PNG instance images take their place);
// its resolution stays, oracle variants stay. run.json records the source as run.
// A variant reading a mask set (files@WxH, the generator's segmentor run at a smaller image size)
// has no counterpart in one results file or PNG folder: with such an SRC it reads SRC's masks
// resized down to the set's size (the resizing ablation, not a segmentor run at that size), which
// a note on stderr says and its records' masks and resolution show. SRC files or files@WxH
// replaces the plain files variants only (the sets are the dataset's mask files too).
void replace_mask_files(runner::ExperimentConfig& config, const std::string& text, const std::string& file) {
  const masks::MaskSource source = masks::MaskSource::parse(text, "--masks");
  const bool files_source = source.kind == masks::MaskSource::Kind::files;
  std::size_t replaced = 0;
  for (runner::CueVariant& v : config.variants) {
    if (!v.cues || v.masks.kind != masks::MaskSource::Kind::files) continue;
    if (v.masks.has_set() && files_source) continue;
    const masks::MaskSource was = v.masks;
    v.masks = source;
    if (was.has_set()) {
      v.masks.width = was.width > 0 ? was.width : was.set_width;
      v.masks.height = was.width > 0 ? was.height : was.set_height;
      std::cerr << "sotbench: note: --masks " << source.name() << ": variant " << v.label << " read the mask set " << was.name()
                << " (a segmentor run at " << was.set_name() << "); it reads " << source.name() << " resized to "
                << v.masks.resolution_name() << " instead\n";
    } else {
      if (source.has_set() && (was.width > source.set_width || was.height > source.set_height))
        throw InputError(file, "--masks", "variant " + v.label + "'s resolution " + was.resolution_name() +
                                             " is larger than the mask set " + source.name() + " (masks are resized down, never up)");
      v.masks.width = was.width;
      v.masks.height = was.height;
    }
    ++replaced;
  }
  if (replaced == 0)
    throw InputError(file, "--masks", "no cue variant of the config reads the mask files (masks \"files\"): nothing to replace");
}

// A mask resolution beyond the dataset's smallest camera image is refused before any tracking (the
// cue generator refuses it per frame, which would make every cue tracklet a failure).
void check_resolutions(const runner::ExperimentConfig& config, const contracts::Dataset& d, const std::string& file) {
  const contracts::ImageSize smallest = d.smallest_camera_image();
  for (std::size_t i = 0; i < config.variants.size(); ++i) {
    const auto& m = config.variants[i].masks;
    if (smallest.width > 0 && (m.width > smallest.width || m.height > smallest.height))
      throw InputError(file, "variants[" + std::to_string(i) + "].resolution",
                            config.variants[i].resolution + " is larger than the dataset's smallest camera image, " +
                                std::to_string(smallest.width) + "x" + std::to_string(smallest.height) + " (masks are scaled down, never up)");
    if (smallest.width > 0 && (m.set_width > smallest.width || m.set_height > smallest.height))
      throw InputError(file, "variants[" + std::to_string(i) + "].masks",
                       m.name() + " is larger than the dataset's smallest camera image, " + std::to_string(smallest.width) + "x" +
                           std::to_string(smallest.height) + " (a mask set is the segmentor run on a smaller image)");
  }
}

// A cue variant reading a mask set (files@WxH) whose folder the dataset lacks (one generated before
// the sets existed, or real nuScenes) is refused before any tracking, with the folder and the sets
// there are (masks::mask_file_path), rather than failing every cue tracklet.
void check_mask_sets(const runner::ExperimentConfig& config, const contracts::Dataset& d, const contracts::TrackletSet& set) {
  if (set.tracklets.empty() || set.tracklets.front().frames.empty()) return;
  std::optional<contracts::Frame> frame;
  for (std::size_t i = 0; i < config.variants.size(); ++i) {
    const runner::CueVariant& v = config.variants[i];
    if (!v.cues || v.points.from_files() || !v.masks.has_set()) continue;
    if (!frame) frame = d.frame(set.tracklets.front().frames.front().keyframe, false);
    if (frame->cameras.empty()) return;
    try {
      (void)masks::mask_file_path(frame->cameras.front(), v.masks);
    } catch (const InputError& e) {
      throw InputError(e.file(), "variants[" + std::to_string(i) + "].masks", e.problem());
    }
  }
}

// The run's steps. A check, an open, a folder, the tracking, the evaluation: run_command below is
// those five calls, and each step is what its name says.

// The run's inputs once checked: the config with the command line's overrides, where it goes, the
// runner's options, and the caches opened once (they wrap the tracking step, never enter it).
struct CheckedRun {
  runner::ExperimentConfig config;
  std::optional<runner::CheckedConfig> checked;  ///< `config`, its trackers built once
  std::string out;
  runner::RunOptions options;
  std::optional<cues::CueCache> cue_cache;
  std::optional<runner::TrackCache> track_cache;
};

// The config as the request gives it: the file (or document) with the command line's overrides.
runner::ExperimentConfig requested_config(const RunRequest& o) {
  runner::ExperimentConfig config = runner::read_experiment_config(o.config_json ? *o.config_json : params::load(o.config), o.config);
  if (!o.dataroot.empty()) config.dataroot = o.dataroot;
  if (!o.version.empty()) config.version = o.version;
  if (o.masks_given) replace_mask_files(config, o.masks, o.config);
  (void)eval_settings_of(config, o.paper, o.config);  // the paper names, before loading
  if (config.dataroot.empty()) throw InputError(o.config, "dataset.dataroot", "not given (set it or pass --dataroot)");
  return config;
}

// No output (the run folder, the caches, the trackers' own files) inside what the run reads; a
// cache outlives runs, so it is never inside the run folder, which holds one run only.
void check_outputs(const runner::ExperimentConfig& config, const std::string& out, const RunRequest& o) {
  std::vector<ReadInput> inputs{{"the dataset", config.dataroot}};
  if (!o.config_json) inputs.push_back({"--config", o.config});
  for (std::size_t i = 0; i < config.trackers.size(); ++i)
    for (const auto& [key, path] : trackers::registry().at(config.trackers[i].name).named_files(config.trackers[i].params))
      inputs.push_back({"trackers[" + std::to_string(i) + "].params." + key, path});
  check_output_path("--out", out, inputs);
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
}

// The caches, opened once: a file in their place, an empty name or an unwritable folder is the error now, before loading.
void open_caches(CheckedRun& run, const RunRequest& o) {
  if (!o.cue_cache.empty()) {
    naming_option("--cue-cache", [&] { run.cue_cache.emplace(o.cue_cache); });
    note_other_programs_entries(o.cue_cache, "cue cache");
    run.options.cue_cache = &*run.cue_cache;
  }
  if (o.track_cache_given) {
    naming_option("--track-cache", [&] { run.track_cache.emplace(o.track_cache); });
    note_other_programs_entries(o.track_cache, "track cache");
    run.options.track_cache = &*run.track_cache;
  }
}

runner::RunOptions::ProgressFn progress_of(const RunRequest& o) {
  if (!o.progress && !o.after_tracklet) return {};
  runner::RunOptions::ProgressFn print = o.progress ? make_progress_printer() : runner::RunOptions::ProgressFn();
  return [print, after = o.after_tracklet](const runner::Progress& p) {
    if (print) print(p);
    if (after) after();
  };
}

// Step 1: everything given is checked before the (long) loading, the trackers built once among it.
void check(CheckedRun& run, const RunRequest& o) {
  run.options.shard = runner::Shard::parse(o.shard);
  run.config = requested_config(o);
  run.out = o.out.empty() ? run.config.output : o.out;
  check_outputs(run.config, run.out, o);
  run.checked.emplace(runner::check_trackers_build(run.config));  // before the run folder: a tracker that cannot be built leaves nothing behind
  run.options.threads = o.threads;
  run.options.resume = o.resume;
  run.options.strict = o.strict;
  run.options.progress = progress_of(o);
  open_caches(run, o);
}

// Step 2: the dataset and its tracklets, and what can be checked only against them.
LoadedTracklets open_data(const CheckedRun& run, const RunRequest& o) {
  const runner::ExperimentConfig& config = run.config;
  LoadedTracklets loaded = load_tracklets(dataset_options_of(config, o.threads, o.config));
  check_resolutions(config, loaded.dataset, o.config);
  check_mask_sets(config, loaded.dataset, loaded.set);
  if (loaded.set.tracklets.empty())  // before the run folder: nothing to run leaves nothing behind
    throw InputError(o.config, config.scenes.empty() ? "split" : "scenes",
                     "the selection (split " + quote_for_error(config.scenes.empty() ? config.split : "custom") + ", categories " +
                         (config.categories.empty() ? std::string("all")
                                                    : quote_for_error(config.categories.front()) + (config.categories.size() > 1 ? " ..." : "")) +
                         ") has no tracklet in " + config.dataroot);
  return loaded;
}

// Step 3: the run folder, new or resumed, its header naming the inputs.
void prepare_folder(const CheckedRun& run, const LoadedTracklets& loaded) {
  runner::prepare_run_folder(run.out,
                             runner::run_header(runner::to_json(run.config), fingerprint_lines_of(loaded.set), loaded.set.tracklets.size(),
                                                run.options.shard, runner::input_hashes(run.config)),
                             run.options.resume);
}

// Step 4: every tracker x variant over the tracklets (src/runner), and its account.
runner::RunOutcome track(const CheckedRun& run, const LoadedTracklets& loaded) {
  const runner::RunOutcome outcome = runner::run_experiment(loaded.dataset, loaded.set, *run.checked, run.out, run.options);
  const runner::ExperimentConfig& config = run.config;
  std::cout << "run: " << outcome.tracklets.size() << " tracklets (" << outcome.resumed << " finished earlier), " << outcome.frames
            << " frames, " << config.run_count() << " run(s) (" << config.trackers.size() << " tracker(s), " << config.variants.size()
            << " variant(s)), " << outcome.files.failures.size() << " failed tracklet x run(s), " << outcome.seconds << " s; frames made "
            << outcome.cache_misses << ", reused " << outcome.cache_hits << "\n";
  if (const auto& c = outcome.track_cache)
    std::cerr << "track cache " << run.track_cache->folder() << ": " << c->hits << " of " << (c->hits + c->stored + c->uncacheable)
              << " tracklet x run(s) read from the cache, " << c->stored << " computed and stored (" << c->rejected
              << " corrupt entries replaced), " << c->uncacheable << " not cacheable, " << c->store_failures
              << " could not be stored (" << run.out << "/track_cache.json)\n";
  return outcome;
}

// Step 5: the reports beside the predictions; a shard of several only says how to merge.
RunResult evaluate(const CheckedRun& run, const LoadedTracklets& loaded, const runner::RunOutcome& outcome, const RunRequest& o) {
  RunResult result{run.out, false, outcome.tracklets.size(), outcome.files.failures.size(), outcome.frames, outcome.seconds};
  if (run.options.shard.count > 1) {
    std::cout << "shard " << run.options.shard.text() << ": wrote " << outcome.files.predictions << " and " << outcome.files.failures_file
              << "; combine the shards with: sotbench merge DIR... --out DIR\n";
    return result;
  }
  evaluate_run_folder(run.out, run.config, loaded, outcome.files, o.paper, o.threads);
  result.evaluated = true;
  return result;
}

}  // namespace

std::size_t check_run_request(const RunRequest& o) {
  trackers::register_builtin_trackers();
  CheckedRun run;
  check(run, o);
  return open_data(run, o).set.tracklets.size();
}

RunResult run_command(const RunRequest& o) {
  trackers::register_builtin_trackers();
  CheckedRun run;
  check(run, o);
  const LoadedTracklets loaded = open_data(run, o);
  prepare_folder(run, loaded);
  const runner::RunOutcome outcome = track(run, loaded);
  return evaluate(run, loaded, outcome, o);
}

}  // namespace sot::app

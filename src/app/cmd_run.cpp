// `sotbench run`: an experiment config (configs/experiments/NAME.json) run into an output folder:
// every tracker x cue variant over the selection's tracklets (src/runner), then scored by the OPE
// engine with the reports written beside the predictions (src/runner/README.md).
#include <filesystem>
#include <iostream>
#include <memory>
#include <utility>

#include "src/app/command.hpp"
#include "src/app/options.hpp"
#include "src/app/run_evaluation.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/params.hpp"
#include "src/runner/experiment_config.hpp"
#include "src/runner/run_experiment.hpp"
#include "src/cues/cache.hpp"
#include "src/trackers/registry.hpp"

namespace {

struct RunCommandOptions {
  std::string config, dataroot, version, out, shard = "0/1", reference, cue_cache, track_cache, masks;
  int threads = 0;
  bool resume = false, strict = false, track_cache_given = false, masks_given = false;
};

// `--masks SRC`: every cue variant that reads the dataset's mask files reads SRC instead (real
// nuScenes has no mask files: a segmentor's COCO results or PNG instance images take their place);
// its resolution stays, oracle variants stay. run.json records the source as run.
void replace_mask_files(sot::runner::ExperimentConfig& config, const std::string& text, const std::string& file) {
  const sot::cues::MaskSource source = sot::cues::MaskSource::parse(text, "--masks");
  std::size_t replaced = 0;
  for (sot::runner::CueVariant& v : config.variants) {
    if (!v.cues || v.masks.kind != sot::cues::MaskSource::Kind::files) continue;
    const int width = v.masks.width, height = v.masks.height;
    v.masks = source;
    v.masks.width = width;
    v.masks.height = height;
    ++replaced;
  }
  if (replaced == 0)
    throw sot::InputError(file, "--masks", "no cue variant of the config reads the mask files (masks \"files\"): nothing to replace");
}

// A mask resolution beyond the dataset's smallest camera image is refused before any tracking (the
// cue generator refuses it per frame, which would make every cue tracklet a failure).
void check_resolutions(const sot::runner::ExperimentConfig& config, const sot::nuscenes::Dataset& d, const std::string& file) {
  int width = 0, height = 0;
  for (const auto& sd : d.tables().sample_data)
    if (sd.width > 0 && (width == 0 || sd.width * sd.height < width * height)) width = sd.width, height = sd.height;
  for (std::size_t i = 0; i < config.variants.size(); ++i) {
    const auto& m = config.variants[i].masks;
    if (width > 0 && (m.width > width || m.height > height))
      throw sot::InputError(file, "variants[" + std::to_string(i) + "].resolution",
                            config.variants[i].resolution + " is larger than the dataset's smallest camera image, " +
                                std::to_string(width) + "x" + std::to_string(height) + " (masks are scaled down, never up)");
  }
}

void run(const RunCommandOptions& o) {
  sot::trackers::register_builtin_trackers();
  // Everything given is checked before the (long) loading.
  sot::runner::RunOptions options;
  options.shard = sot::runner::Shard::parse(o.shard);
  if (!o.reference.empty() && o.reference != "paper")
    throw sot::InputError("", "--reference", "unknown reference " + sot::quote_for_error(o.reference) + " (only 'paper')");
  sot::runner::ExperimentConfig config = sot::runner::read_experiment_config(sot::params::load(o.config), o.config);
  if (!o.dataroot.empty()) config.dataroot = o.dataroot;
  if (!o.version.empty()) config.version = o.version;
  if (o.masks_given) replace_mask_files(config, o.masks, o.config);
  (void)sot::app::report_options_of(config, o.reference == "paper", o.config);  // the paper names, before loading
  if (config.dataroot.empty()) throw sot::InputError(o.config, "dataset.dataroot", "not given (set it or pass --dataroot)");
  const std::string out = o.out.empty() ? config.output : o.out;
  // No output (the run folder, the caches) inside what the run reads.
  std::vector<sot::app::ReadInput> inputs{{"the dataset", config.dataroot}, {"--config", o.config}};
  for (std::size_t i = 0; i < config.trackers.size(); ++i)
    for (const auto& [key, path] : sot::trackers::registry().at(config.trackers[i].name).named_files(config.trackers[i].params))
      inputs.push_back({"trackers[" + std::to_string(i) + "].params." + key, path});
  sot::app::check_output_path("--out", out, inputs);
  // A cache outlives runs; the run folder holds one run only (and must be new or empty).
  for (const auto& [option, folder] : {std::pair<const char*, const std::string*>{"--cue-cache", &o.cue_cache}, {"--track-cache", &o.track_cache}}) {
    if (folder->empty()) continue;
    sot::app::check_output_path(option, *folder, inputs);
    if (sot::app::is_inside(*folder, out))
      throw sot::InputError("", option, sot::quote_for_error(*folder) + " is inside --out " + sot::quote_for_error(out) +
                                            ": a cache outlives the run, so keep it beside the run folder");
  }
  for (std::size_t i = 0; i < config.trackers.size(); ++i)  // files the trackers write (external's stderr_log)
    for (const auto& [key, path] : sot::trackers::registry().at(config.trackers[i].name).named_outputs(config.trackers[i].params))
      if (!path.empty()) sot::app::check_output_file("trackers[" + std::to_string(i) + "].params." + key, path, inputs);
  options.threads = o.threads;
  options.resume = o.resume;
  options.strict = o.strict;
  options.cue_cache = o.cue_cache;
  if (!o.cue_cache.empty()) (void)sot::cues::CueCache(o.cue_cache);  // a file there: the error now, not after loading
  if (o.track_cache_given) {
    options.track_cache = o.track_cache;
    (void)sot::runner::TrackCache(o.track_cache);  // empty, a file, unwritable: the error now
  }
  options.progress = sot::app::make_progress_printer();

  const sot::app::LoadedTracklets loaded = sot::app::load_tracklets(sot::app::dataset_options_of(config, o.threads, o.config));
  check_resolutions(config, loaded.dataset, o.config);
  if (loaded.set.tracklets.empty())  // before the run folder: nothing to run leaves nothing behind
    throw sot::InputError(o.config, config.scenes.empty() ? "split" : "scenes",
                          "the selection (split " + sot::quote_for_error(config.scenes.empty() ? config.split : "custom") +
                              ", categories " + (config.categories.empty() ? std::string("all") : sot::quote_for_error(config.categories.front()) +
                              (config.categories.size() > 1 ? " ..." : "")) + ") has no tracklet in " + config.dataroot);
  const auto fingerprint = sot::app::fingerprint_lines_of(loaded.set);
  sot::runner::prepare_run_folder(out, sot::runner::run_header(sot::runner::to_json(config), fingerprint,
                                                                loaded.set.tracklets.size(), options.shard,
                                                                sot::runner::input_hashes(config)),
                                  o.resume);
  const sot::runner::RunOutcome outcome = sot::runner::run_experiment(loaded.dataset, loaded.set, config, out, options);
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
    return;
  }
  sot::app::evaluate_run_folder(out, config, loaded, outcome.files, o.reference == "paper", o.threads);
}

const sot::app::RegisterCommand kRun(
    "run", "Run an experiment config: trackers x cue variants over the tracklets, records, then the OPE reports",
    [](CLI::App& sub) {
      auto o = std::make_shared<RunCommandOptions>();
      sub.add_option("--config", o->config, "experiment config (configs/experiments/NAME.json)")->required();
      sub.add_option("--dataroot", o->dataroot, "nuScenes dataroot (overrides the config's dataset.dataroot)");
      sub.add_option("--version", o->version, "version folder (overrides the config's dataset.version)");
      sub.add_option("--out", o->out, "output folder (overrides the config's output; new or empty unless --resume)");
      sot::app::add_threads_option(sub, o->threads, "threads; results do not depend on it");
      sub.add_flag("--resume", o->resume, "continue the run in --out: finished tracklets are kept, the final files are the same");
      sub.add_option("--shard", o->shard, "i/N: run only the tracklets t with t mod N = i (0 <= i < N); combine with `sotbench merge`")
          ->capture_default_str();
      sub.add_option("--cue-cache", o->cue_cache,
                     "cue cache folder (src/cues/README.md): cues stored per keyframe and cue configuration, read back by later runs (same results)");
      sub.add_option("--track-cache", o->track_cache,
                     "track cache folder (src/runner/README.md): each tracklet x tracker x variant stored, read back by later runs "
                     "and other experiments with the same inputs (same results)")
          ->each([o](const std::string&) { o->track_cache_given = true; });
      CLI::Option* masks = sub.add_option("--masks", o->masks,
                     "files, oracle, coco:FILE or png:DIR: the mask source of every cue variant that reads the dataset's mask files "
                     "(e.g. a segmentor's masks on real nuScenes); resolutions and oracle variants stay");
      sub.add_flag("--strict", o->strict, "stop at the first failing tracklet (exit 2) instead of recording it");
      sub.add_option("--reference", o->reference, "'paper': show the paper's numbers and the difference in the reports");
      sub.callback([o, masks] {
        o->masks_given = masks->count() > 0;
        run(*o);
      });
    });

}  // namespace

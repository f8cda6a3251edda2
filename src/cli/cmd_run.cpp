// `sotbench run`: an experiment config (configs/experiments/NAME.json) run into an output folder:
// every tracker x cue variant over the selection's tracklets (src/runner), then scored by the OPE
// engine with the reports written beside the predictions (src/runner/README.md).
#include <memory>

#include "src/cli/cli_options.hpp"
#include "src/cli/command.hpp"
#include "src/app/dataset_options.hpp"
#include "src/app/options.hpp"
#include "src/app/run_command.hpp"

namespace {

const sot::cli::Command kRun{
    "run", "Run an experiment config: trackers x cue variants over the tracklets, records, then the OPE reports",
    [](CLI::App& sub) {
      auto o = std::make_shared<sot::app::RunRequest>();
      sub.add_option("--config", o->config, "experiment config (configs/experiments/NAME.json)")->required();
      sot::cli::add_dataset_override_options(sub, o->dataroot, o->version, "the config's dataset");
      sub.add_option("--out", o->out, "output folder (overrides the config's output; new or empty unless --resume)");
      sot::cli::add_threads_option(sub, o->threads, "threads; results do not depend on it");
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
                     "files, files@WxH, oracle, coco:FILE or png:DIR: the mask source of every cue variant that reads the dataset's "
                     "mask files (e.g. a segmentor's masks on real nuScenes); resolutions and oracle variants stay; a variant reading a "
                     "mask set (files@WxH) reads a coco, png or oracle source resized to the set's size (a note says so)");
      sub.add_flag("--strict", o->strict, "stop at the first failing tracklet (exit 2) instead of recording it");
      sub.add_flag("--paper", o->paper, "show the paper's numbers and the difference in the reports");
      sub.callback([o, masks] {
        o->masks_given = masks->count() > 0;
        (void)sot::app::run_command(*o);
      });
    }};

}  // namespace

sot::cli::Command sot::cli::cmd_run() { return kRun; }

// `sotbench slurm`: an experiment config checked as `sotbench run` checks it, then submitted to
// Slurm: an array job of N tasks (task i: `sotbench run --shard i/N --resume` into DIR/shard-i) and
// a merge job after it (`sotbench merge` into DIR/merged) (src/runner/README.md, "Shards and batch
// schedulers").
#include <filesystem>
#include <memory>
#include <system_error>

#include "src/cli/cli_options.hpp"
#include "src/cli/command.hpp"
#include "src/app/slurm.hpp"
#include "src/core/error.hpp"

namespace {

const sot::cli::Command kSlurm{
    "slurm", "Submit an experiment config to Slurm: an array job of N shards, then a merge job into DIR/merged",
    [](CLI::App& sub) {
      auto o = std::make_shared<sot::app::SlurmRequest>();
      sot::app::RunRequest& run = o->run;
      sub.add_option("--config", run.config, "experiment config (configs/experiments/NAME.json)")->required();
      sub.add_option("--shards", o->shards, "N: the array's tasks, task i runs shard i/N (1..100000)")->required();
      sub.add_option("--out", run.out, "folder of the submission (new or empty): shard-i/, merged/, slurm/ (scripts, logs)")->required();
      sot::cli::add_dataset_override_options(sub, run.dataroot, run.version, "the config's dataset");
      sot::cli::add_threads_option(sub, run.threads, "threads of each task and of the merge (0: --cpus-per-task)");
      CLI::Option* masks = sub.add_option("--masks", run.masks, "as `sotbench run --masks`: files, files@WxH, oracle, coco:FILE or png:DIR");
      sub.add_option("--cue-cache", run.cue_cache, "as `sotbench run --cue-cache` (a folder the tasks share)");
      sub.add_option("--track-cache", run.track_cache, "as `sotbench run --track-cache` (a folder the tasks share)")
          ->each([o](const std::string&) { o->run.track_cache_given = true; });
      sub.add_flag("--strict", run.strict, "as `sotbench run --strict`: a task stops at its first failing tracklet");
      sub.add_flag("--paper", run.paper, "the paper's numbers in the merged run's reports");
      sub.add_option("--partition", o->partition, "#SBATCH --partition (default: the cluster's)");
      sub.add_option("--time", o->time, "#SBATCH --time of each job, e.g. 02:00:00 (default: the partition's)");
      sub.add_option("--cpus-per-task", o->cpus_per_task, "#SBATCH --cpus-per-task (default: --threads)")->check(CLI::Range(1, sot::app::kMaxThreads));
      sub.add_option("--mem", o->mem, "#SBATCH --mem of each job, e.g. 8G (default: the partition's)");
      sub.add_option("--merged", o->merged, "folder of the merged run (new or empty, beside --out; default <out>/merged), as given: "
                                            "the jobs run in this working folder, so the reports name the path as written here");
      sub.add_option("--job-name", o->job_name, "job name (default sotbench-<config name>; the merge job adds -merge)");
      sub.add_option("--sbatch", o->sbatch, "the program that submits (default sbatch, from PATH)")->capture_default_str();
      sub.add_flag("--wait", o->wait, "wait until the merge job has ended (sbatch --wait); exit 2 when it failed");
      sub.add_flag("--dry-run", o->dry_run, "print the two scripts; write and submit nothing");
      sub.callback([o, masks] {
        o->run.masks_given = masks->count() > 0;
        std::error_code ec;
        o->program = std::filesystem::read_symlink("/proc/self/exe", ec).string();
        if (ec) throw sot::InputError("/proc/self/exe", "", "cannot tell where this sotbench binary is: " + ec.message());
        (void)sot::app::slurm_command(*o);
      });
    }};

}  // namespace

sot::cli::Command sot::cli::cmd_slurm() { return kSlurm; }

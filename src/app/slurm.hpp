#pragma once
// `sotbench slurm` as a function: an experiment config checked as `sotbench run` checks it, then
// submitted to Slurm as an array job (task i runs shard i/N with --resume, so a requeued task
// continues) and a merge job that starts after every task has ended (afterany) and runs `sotbench
// merge` over the shard folders (src/runner/README.md, "Shards and batch schedulers").
#include <string>
#include <vector>

#include "src/app/run_command.hpp"

namespace sot::app {

struct SlurmRequest {
  /// The run as `sotbench run` would take it: config, dataset overrides, masks, caches, threads,
  /// strict, paper. Its `out` is the submission's folder (below), its `shard` and `resume` are unused.
  RunRequest run;
  int shards = 0;                  ///< N: the array's tasks, shard i/N each (1..100000)
  int cpus_per_task = 0;           ///< 0 = --threads (1 when --threads is 0)
  std::string partition, time, mem, job_name;  ///< "" = Slurm's default (job name: sotbench-<config stem>)
  std::string merged;              ///< the merged run's folder, as given ("" = <out>/merged); new or empty
  std::string sbatch = "sbatch";   ///< the submitting program (a name in PATH or a path)
  std::string program;             ///< the absolute path of the sotbench binary the jobs run
  bool dry_run = false;            ///< print the scripts, write and submit nothing
  bool wait = false;               ///< wait for the merge job (sbatch --wait) and fail when it fails
};

/// The two batch scripts of a submission.
struct SlurmScripts {
  std::string folder;              ///< <out>/slurm (absolute)
  std::string array_path, merge_path;
  std::string array, merge;        ///< their text
};

struct SlurmSubmission {
  SlurmScripts scripts;
  std::string array_job, merge_job;  ///< Slurm's job ids ("" with dry_run)
};

/// The merged run's folder of a request: --merged as given (the jobs run in this working folder,
/// so a relative path means what it means here, and the report names it so), else <out>/merged.
std::string merged_folder(const SlurmRequest& request);

/// Checks the request's own options (shards, time, memory, partition, job name, cpus, the
/// program), each error an InputError naming the option; nothing is read or written.
void check_slurm_options(const SlurmRequest& request);

/// The scripts of the request (pure: the paths are made absolute against the working folder).
SlurmScripts slurm_scripts(const SlurmRequest& request);

/// `sotbench slurm`: the options checked, the run checked as `sotbench run` checks it (config,
/// dataset, trackers, outputs, and the selection: at least `shards` tracklets), <out> new or empty;
/// then the scripts written atomically into <out>/slurm and submitted with `sbatch --parsable`
/// (fork/exec, no shell), the ids printed. With dry_run the scripts are printed instead. Throws
/// InputError for everything refused before the submission, and when sbatch fails (its message).
SlurmSubmission slurm_command(const SlurmRequest& request);

}  // namespace sot::app

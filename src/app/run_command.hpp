#pragma once
// `sotbench run` as a function: an experiment config run into its output folder (every tracker x
// cue variant over the selection's tracklets, src/runner), then scored by the OPE engine with the
// reports written beside the predictions. The command line (cmd_run.cpp) and the Python module
// (src/python) both call it, so a run from Python is the command's run.
#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace sot::app {

struct RunRequest {
  std::string config;                        ///< the config file (named in errors; "" with config_json only)
  std::optional<nlohmann::json> config_json; ///< the config document itself (else read from `config`)
  std::string dataroot, version, out;        ///< overrides of the config's dataset and output ("" = the config's)
  std::string shard = "0/1", cue_cache, track_cache, masks;
  bool paper = false;  ///< --paper: the paper's rows in the reports
  int threads = 0;
  bool resume = false, strict = false, track_cache_given = false, masks_given = false;
  bool progress = true;                      ///< the progress line on stderr
  /// Called after each finished tracklet (from worker threads, one call at a time); an exception
  /// it throws stops the run, with the finished tracklets kept for --resume (the Python module
  /// stops a run on Ctrl-C this way).
  std::function<void()> after_tracklet;
};

struct RunResult {
  std::string out;          ///< the run folder
  bool evaluated = false;   ///< false for one shard of several (no reports yet)
  std::size_t tracklets = 0, failures = 0;
  long frames = 0;          ///< tracklet frames of the run (its shard)
  double seconds = 0;       ///< wall time of the tracking loop
};

/// The checks of `run_command` before it writes anything (its steps 1 and 2): the config with the
/// overrides, the outputs, the trackers built once, the caches opened, the dataset loaded and the
/// selection's tracklets. `sotbench slurm` runs them before it submits. Returns the number of
/// tracklets of the selection. Throws InputError as run_command does.
std::size_t check_run_request(const RunRequest& request);

/// Runs the experiment as `sotbench run` does, printing what the command prints. Throws InputError
/// for everything the command refuses (before any tracking where it can).
RunResult run_command(const RunRequest& request);

}  // namespace sot::app

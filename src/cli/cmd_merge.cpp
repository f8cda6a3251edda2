// `sotbench merge`: combines the output folders of `sotbench run --shard i/N` (i = 0..N-1) into
// one folder with the same predictions, failures and reports as one unsharded run.
#include <iostream>
#include <memory>

#include "src/cli/cli_options.hpp"
#include "src/cli/command.hpp"
#include "src/app/dataset_options.hpp"
#include "src/app/options.hpp"
#include "src/app/run_evaluation.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/staged_folder.hpp"
#include "src/runner/run_folder.hpp"
#include "src/trackers/registry.hpp"

namespace {

struct MergeOptions {
  std::vector<std::string> dirs;
  std::string out, dataroot, version;
  bool paper = false;
  int threads = 0;
};

void run(const MergeOptions& o) {
  sot::trackers::register_builtin_trackers();
  std::vector<sot::app::ReadInput> inputs{{"the dataset", o.dataroot}};
  for (const std::string& d : o.dirs) inputs.push_back({"the shard folder", d});
  sot::app::check_output_path("--out", o.out, inputs);
  // Written whole into a sibling of --out and moved into place at the end: a merge that fails
  // or is killed leaves --out as it was (src/core/staged_folder.hpp).
  sot::ReplacePolicy policy;
  policy.hint = "merge writes into a new or empty --out";
  sot::StagedFolder staged(o.out, policy);
  const std::string& dir = staged.staging();
  // The shards are checked (one run, every shard once, every tracklet's part sound) before the merge.
  const sot::runner::Assembled files = [&] {
    try {
      return sot::runner::merge_shards(o.dirs, dir);
    } catch (const sot::runner::UnsoundShardError& e) {  // the command says how to finish the shard
      throw sot::InputError(e.file(), e.where(), e.problem() + " (finish that shard: `sotbench run` with its --shard and --resume recomputes it)");
    }
  }();
  const nlohmann::json header = sot::runner::read_run_header(dir);
  const std::string run_json = o.dirs.front() + "/run.json";  // what errors name (the staging folder goes away)
  sot::runner::ExperimentConfig config = sot::runner::read_experiment_config(header["config"], run_json);
  if (!o.dataroot.empty()) config.dataroot = o.dataroot;
  if (!o.version.empty()) config.version = o.version;
  sot::app::check_output_path("--out", o.out, {{"the dataset", config.dataroot}});  // the shards' dataroot, now known
  const sot::app::LoadedTracklets loaded = sot::app::load_tracklets(sot::app::dataset_options_of(config, o.threads, run_json));
  if (sot::app::fingerprint_lines_of(loaded.set) != header["fingerprint"].get<std::vector<std::string>>())
    throw sot::InputError(run_json, "fingerprint", "differs from the data at " + config.dataroot + " (another dataset or version)");
  std::cout << "merge: " << o.dirs.size() << " shard folder(s), " << files.records << " records, " << files.failures.size()
            << " failed tracklet x run(s)\n";
  sot::app::evaluate_run_folder(dir, config, loaded, files, o.paper, o.threads, o.out);
  staged.commit();
}

const sot::cli::Command kMerge{
    "merge", "Combine the output folders of `sotbench run --shard i/N` into one run and evaluate it", [](CLI::App& sub) {
      auto o = std::make_shared<MergeOptions>();
      sub.add_option("DIR", o->dirs, "the shard folders, one per shard 0..N-1 (any order)")->required();
      sub.add_option("--out", o->out, "output folder of the merged run (new or empty)")->required();
      sot::cli::add_dataset_override_options(sub, o->dataroot, o->version, "the shards' run.json");
      sot::cli::add_threads_option(sub, o->threads, "threads of the evaluation; results do not depend on it");
      sub.add_flag("--paper", o->paper, "show the paper's numbers and the difference in the reports");
      sub.callback([o] { run(*o); });
    }};

}  // namespace

sot::cli::Command sot::cli::cmd_merge() { return kMerge; }

#pragma once
// `sotbench eval` as functions: saved predictions read, then scored and reported along the one path
// from records to reports (scoring.hpp). The command line (cmd_eval.cpp) and the Python module
// (src/python: `sotbench.evaluate`) both call them, so the numbers are the command's.
#include <string>
#include <vector>

#include "src/app/dataset_options.hpp"
#include "src/app/scoring.hpp"
#include "src/contracts/eval_settings.hpp"
#include "src/contracts/records.hpp"

namespace sot::app {

struct EvalRequest {
  DatasetOptions data;
  std::string out = "eval-out", overlap = "reference", error = "3d";
  std::string default_tracker;
  std::vector<std::string> predictions;
  contracts::Breakdowns breakdowns;     ///< --range-edges, --density-edges, --static-threshold, --by-var
  contracts::ReportSettings report;     ///< --paper, --paper-table, --paper-name, --floors
  bool allow_missing = false, no_plots = false, json_tracklets = false;
  /// How errors name the settings: the command's flags, or the caller's (Python's keywords).
  SettingNames names = eval_flag_names();
};

/// The engine's and the report writer's settings of a request (eval_settings_of, with --overlap,
/// --error, --allow-missing and the output options). Throws InputError naming the option.
EvalSettings eval_settings_of(const EvalRequest& request);

/// The tracker records of each predictions file of the request (records without a tracker name
/// take --tracker, else the file's stem).
std::vector<contracts::TrackRecordSet> read_predictions(const EvalRequest& request);

/// `sotbench eval`: checks, loads, scores, writes the reports into request.out and prints the summary.
void eval_command(const EvalRequest& request);

}  // namespace sot::app

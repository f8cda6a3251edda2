#pragma once
// `sotbench eval` as functions: the options checked into the engine's settings, saved predictions
// scored against the protocol's tracklets, the reports written. The command line (cmd_eval.cpp)
// and the Python module (src/python: `sotbench.evaluate`) both call them, so the numbers are the
// command's.
#include <string>
#include <vector>

#include "eval/evaluate.hpp"
#include "eval/report.hpp"
#include "src/app/dataset_options.hpp"
#include "src/contracts/records.hpp"

namespace sot::app {

struct EvalRequest {
  DatasetOptions data;
  std::string out = "eval-out", overlap = "reference", error = "3d";
  std::string default_tracker, paper_table = "table1";
  bool paper = false;  ///< --paper: the paper's rows beside ours
  std::vector<std::string> predictions, by_var, paper_names;
  std::vector<double> range_edges{30.0};
  std::vector<int> density_edges{50, 300};
  double static_threshold_m = 0.5;
  bool allow_missing = false, no_plots = false, floors = false, json_tracklets = false;
};

/// The engine's and the report writer's settings of a request. Throws InputError naming the option
/// (--overlap, --range-edges, --paper-name, ...) for a value the command refuses.
struct EvalSettings {
  eval::EvalConfig config;
  eval::ReportOptions report;
};
EvalSettings eval_settings_of(const EvalRequest& request);

/// The tracker records of each predictions file of the request (records without a tracker name
/// take --tracker, else the file's stem).
std::vector<contracts::TrackRecordSet> read_predictions(const EvalRequest& request);

/// Scores `predictions` against the selection's tracklets (select_tracklets or load_tracklets of
/// the request's split, scenes and categories; request.data.dataroot is the one the report names).
eval::EvalResult evaluate_predictions(const EvalRequest& request, const EvalSettings& settings, const nuscenes::TrackletSet& set,
                                      const std::vector<std::string>& categories,
                                      const std::vector<contracts::TrackRecordSet>& predictions);

/// `sotbench eval`: checks, loads, scores, writes the reports into request.out and prints the summary.
void eval_command(const EvalRequest& request);

}  // namespace sot::app

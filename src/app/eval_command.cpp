#include "src/app/eval_command.hpp"

#include <filesystem>
#include <iostream>

#include "eval/paper_reference.hpp"
#include "eval/tracklet_adapter.hpp"
#include "src/app/eval_summary.hpp"
#include "src/app/options.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"

namespace sot::app {

EvalSettings eval_settings_of(const EvalRequest& o) {
  check_bucket_edges("--range-edges", o.range_edges);
  check_bucket_edges("--density-edges", std::vector<double>(o.density_edges.begin(), o.density_edges.end()));
  EvalSettings s;
  eval::EvalConfig& config = s.config;
  try {
    config.overlap_mode = eval::parse_overlap_mode(o.overlap);
    config.error_mode = eval::parse_error_mode(o.error);
  } catch (const std::invalid_argument& e) {
    throw InputError("", "--overlap / --error", e.what());
  }
  if (!(o.static_threshold_m >= 1e-6 && o.static_threshold_m <= 1e6))
    throw InputError("", "--static-threshold", "expected a number of metres in [1e-06, 1e+06], got " + std::to_string(o.static_threshold_m));
  config.range_edges = o.range_edges;
  config.density_edges = o.density_edges;
  config.static_threshold_m = o.static_threshold_m;
  config.var_breakdowns = o.by_var;
  config.allow_missing = o.allow_missing;
  config.floors = o.floors;
  config.threads = o.data.threads;

  eval::ReportOptions& report = s.report;
  report.paper_reference = o.paper;
  const auto paper_table = eval::parse_paper_main_table(o.paper_table);
  if (!paper_table)
    throw InputError("", "--paper-table", "unknown table " + quote_for_error(o.paper_table) + " (table1, table3 or table6)");
  report.paper_table = *paper_table;
  for (const auto& pair : o.paper_names) {
    const auto eq = pair.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == pair.size())
      throw InputError("", "--paper-name", "expected TRACKER=PAPER_ROW or TRACKER/VARIANT=PAPER_ROW, got " + quote_for_error(pair));
    const std::string row = pair.substr(eq + 1);
    if (!eval::find_paper_row_named(eval::paper_rows(eval::paper_tables(), report.paper_table), row))
      throw InputError("", "--paper-name", "no row " + quote_for_error(row) + " in the paper's " + o.paper_table);
    report.paper_names[pair.substr(0, eq)] = row;
  }
  report.inputs = o.predictions;
  report.plots = !o.no_plots;
  report.json_tracklets = o.json_tracklets;
  return s;
}

std::vector<contracts::TrackRecordSet> read_predictions(const EvalRequest& o) {
  std::vector<contracts::TrackRecordSet> predictions;
  for (const auto& file : o.predictions) {
    const std::string tracker = o.default_tracker.empty() ? std::filesystem::path(file).stem().string() : o.default_tracker;
    predictions.push_back(contracts::read_records(file, tracker));
  }
  return predictions;
}

eval::EvalResult evaluate_predictions(const EvalRequest& o, const EvalSettings& settings, const nuscenes::TrackletSet& set,
                                      const std::vector<std::string>& categories,
                                      const std::vector<contracts::TrackRecordSet>& predictions) {
  // Ground truth: the protocol's tracklets, through the thin adapter.
  const auto& fp = set.fingerprint;
  const eval::GroundTruth gt = eval::ground_truth_from(
      set, categories,
      {"Dataset: nuScenes " + fp.version + " (" + o.data.dataroot + "), split " + fp.split, "Tracklet rule: " + fp.rule});
  const eval::GroundTruthIndex index(gt);
  return eval::evaluate(index, predictions, settings.config);
}

void eval_command(const EvalRequest& o) {
  // Options and the output folder are checked before the (long) loading and scoring.
  std::vector<ReadInput> inputs{{"the dataset", o.data.dataroot}};
  for (const std::string& p : o.predictions) inputs.push_back({"--predictions", p});
  check_output_path("--out", o.out, inputs);
  const EvalSettings settings = eval_settings_of(o);
  check_output_folder(o.out, eval::report_folder_policy());

  const auto loaded = load_tracklets(o.data);  // the names checked before the scoring
  const std::vector<contracts::TrackRecordSet> predictions = read_predictions(o);
  const eval::EvalResult result = evaluate_predictions(o, settings, loaded.set, loaded.categories, predictions);
  const auto files = eval::write_reports(result, o.out, settings.report);

  // A short summary on stdout: the fingerprint, then each run's Mean.
  print_eval_summary(std::cout, result, settings.report);
  for (const auto& f : files) std::cout << "wrote " << f << "\n";
}

}  // namespace sot::app

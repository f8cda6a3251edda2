// `sotbench eval`: scores saved predictions against the nuScenes ground truth (OPE Success /
// Precision, PROTOCOL section 3) and writes the reports (eval/README.md).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

#include "datasets/nuscenes/tracklets.hpp"
#include "eval/evaluate.hpp"
#include "eval/report.hpp"
#include "eval/tracklet_adapter.hpp"
#include "src/app/command.hpp"
#include "src/app/dataset_options.hpp"
#include "src/app/eval_summary.hpp"
#include "src/app/options.hpp"
#include "eval/paper_reference.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"

namespace {

struct EvalOptions {
  sot::app::DatasetOptions data;
  std::string out = "eval-out", overlap = "reference", error = "3d";
  std::string reference, default_tracker, paper_table = "table1";
  std::vector<std::string> predictions, by_var, paper_names;
  std::vector<double> range_edges{30.0};
  std::vector<int> density_edges{50, 300};
  double static_threshold_m = 0.5;
  bool allow_missing = false, no_plots = false, floors = false, json_tracklets = false;
};

void run(const EvalOptions& o) {
  // Options and the output folder are checked before the (long) loading and scoring.
  std::vector<sot::app::ReadInput> inputs{{"the dataset", o.data.dataroot}};
  for (const std::string& p : o.predictions) inputs.push_back({"--predictions", p});
  sot::app::check_output_path("--out", o.out, inputs);
  sot::app::check_bucket_edges("--range-edges", o.range_edges);
  sot::app::check_bucket_edges("--density-edges", std::vector<double>(o.density_edges.begin(), o.density_edges.end()));
  sot::check_output_folder(o.out, sot::eval::report_folder_policy());
  sot::eval::EvalConfig config;
  try {
    config.overlap_mode = sot::eval::parse_overlap_mode(o.overlap);
    config.error_mode = sot::eval::parse_error_mode(o.error);
  } catch (const std::invalid_argument& e) {
    throw sot::InputError("", "--overlap / --error", e.what());
  }
  config.range_edges = o.range_edges;
  config.density_edges = o.density_edges;
  config.static_threshold_m = o.static_threshold_m;
  config.var_breakdowns = o.by_var;
  config.allow_missing = o.allow_missing;
  config.floors = o.floors;
  config.threads = o.data.threads;

  sot::eval::ReportOptions report;
  if (!o.reference.empty() && o.reference != "paper")
    throw sot::InputError("", "--reference", "unknown reference '" + o.reference + "' (only 'paper')");
  report.paper_reference = o.reference == "paper";
  const auto paper_table = sot::eval::parse_paper_main_table(o.paper_table);
  if (!paper_table)
    throw sot::InputError("", "--paper-table", "unknown table " + sot::quote_for_error(o.paper_table) + " (table1, table3 or table6)");
  report.paper_table = *paper_table;
  for (const auto& pair : o.paper_names) {
    const auto eq = pair.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == pair.size())
      throw sot::InputError("", "--paper-name", "expected TRACKER=PAPER_ROW or TRACKER/VARIANT=PAPER_ROW, got " + sot::quote_for_error(pair));
    const std::string row = pair.substr(eq + 1);
    if (!sot::eval::find_paper_row_named(sot::eval::paper_rows(sot::eval::paper_tables(), report.paper_table), row))
      throw sot::InputError("", "--paper-name", "no row " + sot::quote_for_error(row) + " in the paper's " + o.paper_table);
    report.paper_names[pair.substr(0, eq)] = row;
  }
  report.inputs = o.predictions;
  report.plots = !o.no_plots;
  report.json_tracklets = o.json_tracklets;

  // Ground truth: the protocol's tracklets, through the thin adapter.
  const auto loaded = sot::app::load_tracklets(o.data);
  const auto& fp = loaded.set.fingerprint;
  const sot::eval::GroundTruth gt = sot::eval::ground_truth_from(
      loaded.set, loaded.categories,
      {"Dataset: nuScenes " + fp.version + " (" + o.data.dataroot + "), split " + fp.split, "Tracklet rule: " + fp.rule});
  const sot::eval::GroundTruthIndex index(gt);

  std::vector<sot::contracts::TrackRecordSet> predictions;
  for (const auto& file : o.predictions) {
    const std::string tracker = o.default_tracker.empty() ? std::filesystem::path(file).stem().string() : o.default_tracker;
    predictions.push_back(sot::contracts::read_records(file, tracker));
  }
  const sot::eval::EvalResult result = sot::eval::evaluate(index, predictions, config);
  const auto files = sot::eval::write_reports(result, o.out, report);

  // A short summary on stdout: the fingerprint, then each run's Mean.
  sot::app::print_eval_summary(std::cout, result, report);
  for (const auto& f : files) std::cout << "wrote " << f << "\n";
}

const sot::app::RegisterCommand kEval(
    "eval", "Score saved predictions (OPE Success / Precision) and write Markdown, LaTeX, CSV, JSON and PNG reports",
    [](CLI::App& sub) {
      auto o = std::make_shared<EvalOptions>();
      o->data.categories = {"Car", "Pedestrian", "Truck", "Trailer", "Bus"};  // Table I
      sot::app::add_dataset_options(sub, o->data);
      sub.add_option("--predictions", o->predictions, "predictions file (.jsonl or .csv; repeatable)")->required();
      sub.add_option("--out", o->out, "folder for the report files (replaced whole; new, empty or earlier reports only)")
          ->capture_default_str();
      sub.add_option("--overlap", o->overlap, "overlap: reference ([cz-h, cz]), centred ([cz-h/2, cz+h/2]) or bev")
          ->capture_default_str();
      sub.add_option("--error", o->error, "error: 3d or bev centre distance")->capture_default_str();
      sub.add_option("--range-edges", o->range_edges, "initial-range bucket edges [m]")->capture_default_str()->delimiter(',');
      sub.add_option("--density-edges", o->density_edges, "GT-box point bucket edges: < e1, e1-e2, > e2 ...")
          ->capture_default_str()
          ->delimiter(',');
      sot::app::check_finite_range(
          sub.add_option("--static-threshold", o->static_threshold_m,
                         "[m] a tracklet is static when every GT centre stays this close to its first (motion breakdown, drift)")
              ->capture_default_str(),
          1e-6, 1e6);
      sub.add_option("--by-var", o->by_var, "break down by this experiment variable (repeatable; default: every one)");
      sub.add_option("--reference", o->reference, "'paper': show the paper's numbers and the difference");
      sub.add_option("--paper-name", o->paper_names,
                     "TRACKER=PAPER_ROW or TRACKER/VARIANT=PAPER_ROW: match a tracker (or one run) to a paper row (repeatable)");
      sub.add_option("--paper-table", o->paper_table, "paper table the main table is compared with: table1, table3 or table6")
          ->capture_default_str();
      sub.add_flag("--floors", o->floors, "add the floor rows: first box kept, constant-velocity oracle of GT boxes 0 and 1");
      sub.add_option("--tracker", o->default_tracker, "tracker name for records without one (default: the file's stem)");
      sub.add_flag("--allow-missing", o->allow_missing, "count missing frames as overlap 0 / error infinity");
      sub.add_flag("--no-plots", o->no_plots, "do not write the PNG plots");
      sub.add_flag("--json-tracklets", o->json_tracklets,
                   "also put the per-tracklet scores (tracklets.csv's rows) into results.json as \"tracklets\"");
      sub.callback([o] { run(*o); });
    });

}  // namespace

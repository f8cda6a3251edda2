#include "src/app/run_evaluation.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "eval/evaluate.hpp"
#include "eval/report.hpp"
#include "eval/tracklet_adapter.hpp"
#include "src/app/eval_summary.hpp"
#include "src/app/progress_line.hpp"
#include "eval/paper_reference.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"

namespace sot::app {

DatasetOptions dataset_options_of(const runner::ExperimentConfig& config, int threads, const std::string& file) {
  DatasetOptions o;
  o.source = file;
  o.dataroot = config.dataroot;
  o.version = config.version;
  o.split = config.split;
  o.scenes = config.scenes;
  o.categories = config.categories;
  o.threads = threads;
  return o;
}

std::vector<std::string> fingerprint_lines_of(const nuscenes::TrackletSet& set) {
  std::vector<std::string> lines;
  std::istringstream in(set.fingerprint.to_text());
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

runner::RunOptions::ProgressFn make_progress_printer(double period_s) {
  auto line = std::make_shared<ProgressLine>(period_s);
  return [line](const runner::Progress& p) {
    line->update(p.tracklets_done == p.tracklets_total, [&] {
      const double fps = p.seconds > 0 ? static_cast<double>(p.frames_done - p.frames_resumed) / p.seconds : 0.0;
      const double eta = fps > 0 ? static_cast<double>(p.frames_total - p.frames_done) / fps : 0.0;
      char text[200];
      std::snprintf(text, sizeof text, "run: %ld / %ld frames (%zu / %zu tracklets), %.0f frames/s, ETA %.0f s", p.frames_done,
                    p.frames_total, p.tracklets_done, p.tracklets_total, fps, eta);
      return std::string(text);
    });
  };
}

eval::ReportOptions report_options_of(const runner::ExperimentConfig& config, bool paper_reference, const std::string& file) {
  eval::ReportOptions report;
  report.title = config.report.title;
  report.paper_reference = paper_reference || config.report.paper;
  const auto table = eval::parse_paper_main_table(config.report.paper_table);
  if (!table) throw InputError(file, "report.paper_table", "unknown paper table " + quote_for_error(config.report.paper_table));
  report.paper_table = *table;
  for (const auto& [run, row] : config.report.paper_names) {
    if (!eval::find_paper_row_named(eval::paper_rows(eval::paper_tables(), report.paper_table), row))
      throw InputError(file, "report.paper_names." + run,
                       "no row " + quote_for_error(row) + " in the paper's " + config.report.paper_table);
    report.paper_names[run] = row;
  }
  return report;
}

void evaluate_run_folder(const std::string& out_dir, const runner::ExperimentConfig& config, const LoadedTracklets& loaded,
                         const runner::Assembled& files, bool paper_reference, int threads, const std::string& shown_dir) {
  const auto& fp = loaded.set.fingerprint;
  const eval::GroundTruth gt = eval::ground_truth_from(
      loaded.set, loaded.categories,
      {"Dataset: nuScenes " + fp.version + " (" + config.dataroot + "), split " + fp.split, "Tracklet rule: " + fp.rule});
  const eval::GroundTruthIndex index(gt);
  eval::EvalConfig ec;
  ec.range_edges = config.breakdowns.range_edges;
  ec.density_edges = config.breakdowns.density_edges;
  ec.static_threshold_m = config.breakdowns.static_threshold_m;
  ec.var_breakdowns = config.breakdowns.variables;
  // A failed tracklet x run has no records: its frames, and only those, count as overlap 0 /
  // error infinity (a frame missing anywhere else is an error).
  for (const runner::Failure& f : files.failures) ec.failed.emplace(f.run, f.tracklet);
  ec.floors = config.report.floors;
  ec.threads = threads;
  std::vector<contracts::TrackRecordSet> predictions;
  if (files.records > 0) predictions.push_back(contracts::read_records(files.predictions, "run"));
  // Where the files are once the run folder is in place (merge writes into a staging folder).
  const std::filesystem::path shown = shown_dir.empty() ? std::filesystem::path(out_dir) : std::filesystem::path(shown_dir);
  const std::string predictions_file = (shown / "predictions.jsonl").string(), failures_file = (shown / "failures.json").string();
  if (predictions.empty()) throw InputError(predictions_file, "", "no records: every tracklet failed (see " + failures_file + ")");
  eval::EvalResult result = eval::evaluate(index, predictions, ec);
  if (!files.failures.empty())
    result.notes.push_back(std::to_string(files.failures.size()) + " tracklet x run(s) failed (" + failures_file +
                           "): their frames are scored as overlap 0 / error infinity");
  eval::ReportOptions report = report_options_of(config, paper_reference, predictions_file);
  report.inputs = {predictions_file};
  const std::string report_dir = (std::filesystem::path(out_dir) / "report").string();
  const auto written = eval::write_reports(result, report_dir, report);
  print_eval_summary(std::cout, result, report);
  std::cout << "wrote " << predictions_file << ", " << failures_file << " and " << written.size() << " report files in "
            << (shown / "report").string() << "\n";
}

}  // namespace sot::app

#pragma once
// What `sotbench run` and `sotbench merge` share: opening the data of an experiment, the progress
// line, and the evaluation of a finished run folder (along the one path from records to reports,
// scoring.hpp, composed here because the runner library does not use eval).
#include <string>
#include <vector>

#include "src/app/dataset_options.hpp"
#include "src/app/scoring.hpp"
#include "src/runner/experiment_config.hpp"
#include "src/runner/run_experiment.hpp"

namespace sot::app {

/// The experiment's selection as DatasetOptions (threads as given; errors name `file`, the config).
DatasetOptions dataset_options_of(const runner::ExperimentConfig& config, int threads, const std::string& file);
/// The fingerprint's lines (ProtocolFingerprint::to_text, one entry per line).
std::vector<std::string> fingerprint_lines_of(const contracts::TrackletSet& set);

/// The run's progress (frames done / total, tracklets, frames per second, ETA) as a ProgressLine
/// (progress_line.hpp) with `period_s` between lines into a log.
runner::RunOptions::ProgressFn make_progress_printer(double period_s = 10.0);

/// The evaluation settings of an experiment's `breakdowns` and `report` blocks (scoring.hpp);
/// `paper_reference` (the command line's --paper) turns the paper's rows on as well. Throws
/// InputError naming `file` and report.paper_names.KEY for a paper row that the chosen paper table
/// does not have.
EvalSettings eval_settings_of(const runner::ExperimentConfig& config, bool paper_reference, const std::string& file);

/// Scores out_dir/predictions.jsonl (a failed tracklet x run counts as overlap 0, and the report
/// says how many failed), writes the reports into out_dir/report (as the config's `report` block
/// says; `paper_reference` forces the paper's rows on) and prints the main table. `shown_dir`:
/// the folder the reports and messages name when out_dir is a staging folder moved there later.
void evaluate_run_folder(const std::string& out_dir, const runner::ExperimentConfig& config, const LoadedTracklets& loaded,
                         const runner::Assembled& files, bool paper_reference, int threads, const std::string& shown_dir = "");

}  // namespace sot::app

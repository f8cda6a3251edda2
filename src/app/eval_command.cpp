#include "src/app/eval_command.hpp"

#include <filesystem>
#include <iostream>

#include "src/app/options.hpp"
#include "src/core/error.hpp"

namespace sot::app {

EvalSettings eval_settings_of(const EvalRequest& o) {
  EvalSettings s = eval_settings_of(o.breakdowns, o.report, "", o.names);
  const auto named = [&](const std::string& key) {
    const auto it = o.names.find(key);
    return it == o.names.end() ? key : it->second;
  };
  try {
    s.config.overlap_mode = eval::parse_overlap_mode(o.overlap);
  } catch (const std::invalid_argument& e) {
    throw InputError("", named("overlap"), e.what());
  }
  try {
    s.config.error_mode = eval::parse_error_mode(o.error);
  } catch (const std::invalid_argument& e) {
    throw InputError("", named("error"), e.what());
  }
  s.config.allow_missing = o.allow_missing;
  s.config.threads = o.data.threads;
  s.report.inputs = o.predictions;
  s.report.plots = !o.no_plots;
  s.report.json_tracklets = o.json_tracklets;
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

void eval_command(const EvalRequest& o) {
  // Options and the output folder are checked before the (long) loading and scoring.
  std::vector<ReadInput> inputs{{"the dataset", o.data.dataroot}};
  for (const std::string& p : o.predictions) inputs.push_back({"--predictions", p});
  check_output_path("--out", o.out, inputs);
  const EvalSettings settings = eval_settings_of(o);
  check_output_folder(o.out, eval::report_folder_policy());

  const auto loaded = load_tracklets(o.data);  // the names checked before the scoring
  const eval::EvalResult result = score_records(loaded.set, loaded.categories, o.data.dataroot, read_predictions(o), settings.config, o.names);
  for (const auto& f : write_reports_and_summary(result, o.out, settings.report)) std::cout << "wrote " << f << "\n";
}

}  // namespace sot::app

#pragma once
// The one path from tracker records to reports, which `sotbench run`, `merge`, `eval` and the
// Python module's evaluate() all take: the evaluation settings (src/contracts/eval_settings.hpp)
// checked into the engine's and the report writer's options, the records scored against the
// protocol's tracklets (the ground truth with its header), the reports written and summarised.
#include <map>
#include <string>
#include <vector>

#include "src/contracts/dataset.hpp"
#include "eval/evaluate.hpp"
#include "eval/report.hpp"
#include "src/contracts/eval_settings.hpp"
#include "src/contracts/records.hpp"

namespace sot::app {

/// How an error names an evaluation setting: key of the settings' schema ("range_edges",
/// "paper_names") -> what the caller calls it (the command line's "--range-edges", Python's
/// "range_edges"). A key not in the map keeps its name.
using SettingNames = std::map<std::string, std::string>;

/// `sotbench eval`'s flags for the settings' keys.
const SettingNames& eval_flag_names();

struct EvalSettings {
  eval::EvalConfig config;
  eval::ReportOptions report;
};

/// The engine's and the report writer's options of the settings, checked once (breakdowns by their
/// schema, paper rows against the paper's tables). InputError naming `file` and the setting, as
/// `names` call it ("--range-edges value 2: edges must increase strictly"; with an empty map and a
/// config: "breakdowns.range_edges[1]: ...", `path_of` giving the block of each part).
EvalSettings eval_settings_of(const contracts::Breakdowns& breakdowns, const contracts::ReportSettings& report,
                              const std::string& file, const SettingNames& names, bool in_config = false);

/// Scores `predictions` against the tracklets' ground truth (header: the dataset, its root and the
/// tracklet rule). The engine's errors name its settings by key; `names` renames them as the caller
/// calls them, and its "allow_missing" entry, when there is one, is how missing frames could be
/// counted (a run, which cannot count them, gives no such entry).
eval::EvalResult score_records(const contracts::TrackletSet& set, const std::vector<std::string>& categories,
                               const std::string& dataroot, const std::vector<contracts::TrackRecordSet>& predictions,
                               const eval::EvalConfig& config, const SettingNames& names = {});

/// Writes the reports of `result` into `dir` and prints the summary on stdout (eval_summary.hpp).
/// Returns the files written.
std::vector<std::string> write_reports_and_summary(const eval::EvalResult& result, const std::string& dir,
                                                   const eval::ReportOptions& report);

}  // namespace sot::app

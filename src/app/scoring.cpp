#include "src/app/scoring.hpp"

#include <iostream>

#include "eval/tracklet_adapter.hpp"
#include "src/app/eval_summary.hpp"
#include "src/core/error.hpp"

namespace sot::app {
namespace {

// The error's setting as the caller names it: "range_edges[1]" -> "--range-edges value 2",
// "paper_names.KEY" -> "--paper-name KEY" (the longest key of `names` that starts `where`).
[[noreturn]] void rethrow_named(const InputError& e, const SettingNames& names) {
  const std::string& where = e.where();
  for (auto it = names.rbegin(); it != names.rend(); ++it) {
    const std::string& key = it->first;
    if (where.compare(0, key.size(), key) != 0) continue;
    const std::string rest = where.substr(key.size());
    if (!rest.empty() && rest[0] != '[' && rest[0] != '.') continue;
    std::string named = it->second;
    if (rest.size() > 2 && rest[0] == '[' && rest.back() == ']') {
      named += " value " + std::to_string(std::stoul(rest.substr(1, rest.size() - 2)) + 1);
    } else if (!rest.empty()) {
      named += " " + rest.substr(1);
    }
    throw InputError(e.file(), named, e.problem());
  }
  throw;
}

}  // namespace

const SettingNames& eval_flag_names() {
  static const SettingNames names{{"range_edges", "--range-edges"},   {"density_edges", "--density-edges"},
                                  {"static_threshold_m", "--static-threshold"}, {"variables", "--by-var"},
                                  {"paper_table", "--paper-table"},   {"paper_names", "--paper-name"},
                                  {"overlap", "--overlap"},           {"error", "--error"},
                                  {"allow_missing", "--allow-missing"}};
  return names;
}

EvalSettings eval_settings_of(const contracts::Breakdowns& breakdowns, const contracts::ReportSettings& report,
                              const std::string& file, const SettingNames& names, bool in_config) {
  EvalSettings s;
  try {
    contracts::check_breakdowns(breakdowns, file, in_config ? "breakdowns" : "");
    s.report = eval::report_options_of(report, file, in_config ? "report" : "");
  } catch (const InputError& e) {
    if (names.empty()) throw;
    rethrow_named(e, names);
  }
  s.config.breakdowns = breakdowns;
  s.config.floors = report.floors;
  return s;
}

eval::EvalResult score_records(const contracts::TrackletSet& set, const std::vector<std::string>& categories,
                               const std::string& dataroot, const std::vector<contracts::TrackRecordSet>& predictions,
                               const eval::EvalConfig& config, const SettingNames& names) {
  const auto& fp = set.fingerprint;
  const eval::GroundTruth gt = eval::ground_truth_from(
      set, categories, {"Dataset: nuScenes " + fp.version + " (" + dataroot + "), split " + fp.split, "Tracklet rule: " + fp.rule});
  const eval::GroundTruthIndex index(gt);
  try {
    return eval::evaluate(index, predictions, config);
  } catch (const eval::MissingFramesError& e) {
    const auto it = names.find("allow_missing");
    if (it == names.end()) throw;
    throw InputError(e.file(), e.where(), e.problem() + " (use " + it->second + " to count them as overlap 0 / error infinity)");
  } catch (const InputError& e) {
    if (names.empty()) throw;
    rethrow_named(e, names);
  }
}

std::vector<std::string> write_reports_and_summary(const eval::EvalResult& result, const std::string& dir,
                                                   const eval::ReportOptions& report) {
  std::vector<std::string> written = eval::write_reports(result, dir, report);
  print_eval_summary(std::cout, result, report);
  return written;
}

}  // namespace sot::app

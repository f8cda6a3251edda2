#pragma once
// The evaluation settings, declared once: the breakdowns the OPE engine cuts its tables by and
// the report's paper and floor rows. An experiment config reads them (its `breakdowns` and `report`
// blocks), `sotbench eval` fills them from its options, the Python module from its keywords, and
// the engine takes them as they are (eval/evaluate.hpp): every default and every check is here.
// They are a contract of their own because the runner carries them to the engine without using it.
#include <map>
#include <string>
#include <vector>

#include "src/core/params.hpp"

namespace sot::contracts {

/// What the engine's tables are broken down by.
struct Breakdowns {
  /// Initial-range buckets [m] (range of the tracklet's first box from the ego vehicle):
  /// < e1, [e1, e2), ..., >= ek. Paper Table IV: {30}.
  std::vector<double> range_edges{30.0};
  /// Point-density buckets of the frame's GT box [points]: < e1, e1..e2 (both inclusive),
  /// then (e2, e3], ..., > ek. Paper Fig. 1: {50, 300} -> < 50, 50-300, > 300.
  std::vector<int> density_edges{50, 300};
  /// Experiment variables to break down by; empty = every variable present in the predictions.
  std::vector<std::string> variables;
  /// A tracklet is static when every GT centre stays within this of its first (bird's-eye) [m]:
  /// the motion breakdown and the drift diagnostics (eval/drift.hpp).
  double static_threshold_m = 0.5;
};

/// The one schema of Breakdowns (the `breakdowns` block): keys range_edges, density_edges,
/// variables, static_threshold_m; edges finite, >= 0 and strictly increasing, the threshold in
/// [1e-6, 1e6] m.
const params::Schema<Breakdowns>& breakdowns_schema();

/// Checks Breakdowns filled elsewhere (command-line options, Python keywords, the engine's input)
/// by breakdowns_schema(): InputError naming `file` and the key path under `path` ("" or e.g.
/// "breakdowns": "breakdowns.range_edges[1]"), with the schema's message.
void check_breakdowns(const Breakdowns& b, const std::string& file = "", const std::string& path = "");

/// How a run is reported beside the paper (the `report` block; `sotbench eval`'s --paper,
/// --paper-table, --paper-name, --floors).
struct ReportSettings {
  std::string title;                    ///< heading of report.md (empty: the engine's default)
  bool paper = false;                   ///< the paper's rows beside ours (as --paper)
  bool floors = false;                  ///< the floor rows (first box kept, constant-velocity oracle)
  std::string paper_table = "table1";   ///< the paper table of the main table: table1, table3, table6
  /// Run -> paper row: key RunKey::slash_label() "tracker/variant" (one run) or "tracker" (every
  /// variant). Whether the paper table has the row is checked by the engine's report options
  /// (eval::report_options_of), which know the paper's tables.
  std::map<std::string, std::string> paper_names;
};

/// The schema of ReportSettings' plain fields (paper_names, a map whose keys name a config's runs,
/// is read beside it by the experiment config).
const params::Schema<ReportSettings>& report_settings_schema();

}  // namespace sot::contracts

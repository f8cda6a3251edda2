#pragma once
// Reports of an evaluation: Markdown and LaTeX (booktabs) tables in the layout of the paper's
// Table I, CSV and JSON with every number, PNG plots of the curves. Each starts with the protocol
// fingerprint (dataset, split, tracklet rule, tracklets and frames per category, overlap mode,
// thresholds).
#include <map>
#include <string>
#include <vector>

#include "eval/evaluate.hpp"
#include "eval/paper_reference.hpp"
#include "src/core/staged_folder.hpp"

namespace sot::eval {

struct ReportOptions {
  std::string title;                              ///< the report's heading (empty: "OPE evaluation (Success / Precision)")
  bool paper_reference = false;                   ///< show the paper's numbers and the difference
  /// The paper table the main table's rows are compared with (the range table always uses Table IV).
  PaperMainTable paper_table = PaperMainTable::table1;
  /// Run -> paper row name, keyed "tracker/variant" (that run) or "tracker" (every variant of it);
  /// a run without an entry is matched by its tracker's name.
  std::map<std::string, std::string> paper_names;
  std::vector<std::string> inputs;                ///< predictions files (listed in the header)
  bool plots = true;
  /// Also plot each category (else only the pooled Mean).
  bool plots_per_category = true;
  /// Also put the per-tracklet scores into results.json ("tracklets": one object per run and
  /// tracklet). Off by default: they are tracklets.csv's rows, and on the val preset they are most
  /// of the file's size (20 of 24 MB for Table I).
  bool json_tracklets = false;
};

/// The report options of the evaluation settings' report part (src/contracts/eval_settings.hpp):
/// title, paper rows, the paper table and the run -> paper row names, each row checked against the
/// paper's table. InputError naming `file` and `path`.paper_table or `path`.paper_names.KEY.
ReportOptions report_options_of(const contracts::ReportSettings& settings, const std::string& file, const std::string& path);

/// The fingerprint lines every report starts with.
std::vector<std::string> fingerprint_lines(const EvalResult& result, const ReportOptions& options);

std::string render_markdown(const EvalResult& result, const ReportOptions& options);
std::string render_latex(const EvalResult& result, const ReportOptions& options);
/// One line per table row and column (categories, Mean): frames, AUCs, paper numbers, both curves.
std::string render_csv(const EvalResult& result, const ReportOptions& options);
/// One line per run and tracklet, grouped by tracklet (each tracklet's runs on adjacent lines, in
/// run order), so the file compresses well.
std::string render_tracklets_csv(const EvalResult& result, const ReportOptions& options);
std::string render_json(const EvalResult& result, const ReportOptions& options);

/// PNG of curves: one line per series, AUC in the legend. `precision` selects the error axis.
struct CurveSeries {
  std::string label;
  Curve curve{};
  double auc = 0;
};
/// Encodes the plot as PNG bytes.
std::string render_curve_png(const std::string& title, bool precision, const std::vector<CurveSeries>& series);

/// PNG of lines y(x): one line per series (the drift curves).
struct XySeries {
  std::string label;
  std::vector<double> x, y;
};
std::string render_xy_png(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                          const std::vector<XySeries>& series);

/// The drift diagnostics (eval/drift.hpp): the Markdown section of report.md, drift.csv (every
/// run, motion and frame index), and the median centre error by frame index of `motion` as curves.
std::string render_drift_markdown(const EvalResult& result);
std::string render_drift_csv(const EvalResult& result);
std::vector<XySeries> drift_curves(const EvalResult& result, int motion);

/// True for the names write_reports writes (report.md, ..., success_*.png, precision_*.png).
bool is_report_file(const std::string& name);
/// The report folder may be new, empty or hold only report files (it is then replaced whole).
ReplacePolicy report_folder_policy();

/// Writes every report file and returns their paths: report.md, tables.tex, results.csv,
/// tracklets.csv, drift.csv, results.json, success_*.png, precision_*.png, drift_*.png. They are written into a staging
/// sibling of out_dir that then replaces out_dir whole (src/core/staged_folder.hpp), so out_dir
/// shows exactly one run. Throws InputError when out_dir holds other files or cannot be written.
std::vector<std::string> write_reports(const EvalResult& result, const std::string& out_dir, const ReportOptions& options);

}  // namespace sot::eval

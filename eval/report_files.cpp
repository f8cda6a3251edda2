// Writes every report file of an evaluation.
#include <filesystem>

#include <tbb/parallel_for.h>

#include "eval/report.hpp"
#include "eval/report_model.hpp"
#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/staged_folder.hpp"

namespace sot::eval {

ReportOptions report_options_of(const contracts::ReportSettings& settings, const std::string& file, const std::string& path) {
  const std::string prefix = path.empty() ? "" : path + ".";
  ReportOptions report;
  report.title = settings.title;
  report.paper_reference = settings.paper;
  const auto table = parse_paper_main_table(settings.paper_table);
  if (!table)
    throw InputError(file, prefix + "paper_table",
                     "unknown paper table " + quote_for_error(settings.paper_table) + " (table1, table3 or table6)");
  report.paper_table = *table;
  for (const auto& [run, row] : settings.paper_names) {
    if (!find_paper_row_named(paper_rows(paper_tables(), report.paper_table), row))
      throw InputError(file, prefix + "paper_names." + run, "no row " + quote_for_error(row) + " in the paper's " + settings.paper_table);
    report.paper_names[run] = row;
  }
  return report;
}

bool is_report_file(const std::string& name) {
  for (const char* fixed : {"report.md", "tables.tex", "results.csv", "tracklets.csv", "drift.csv", "results.json"})
    if (name == fixed) return true;
  const bool png = name.size() > 4 && name.compare(name.size() - 4, 4, ".png") == 0;
  return png && (name.rfind("success_", 0) == 0 || name.rfind("precision_", 0) == 0 || name.rfind("drift_", 0) == 0);
}

ReplacePolicy report_folder_policy() {
  return {false, is_report_file, "only a folder of earlier report files is replaced; choose another folder"};
}

std::vector<std::string> write_reports(const EvalResult& result, const std::string& out_dir, const ReportOptions& options) {
  // Every file goes into a staging sibling that replaces out_dir whole at the end, so the folder
  // shows one run only, even after a kill or a rerun with fewer files (--no-plots).
  StagedFolder staged(out_dir, report_folder_policy());
  std::vector<std::string> written;
  auto put = [&](const std::string& name, const std::string& bytes) {
    write_file_atomically((std::filesystem::path(staged.staging()) / name).string(), bytes);
    written.push_back((std::filesystem::path(out_dir) / name).string());
  };
  put("report.md", render_markdown(result, options));
  put("tables.tex", render_latex(result, options));
  put("results.csv", render_csv(result, options));
  put("tracklets.csv", render_tracklets_csv(result, options));
  put("drift.csv", render_drift_csv(result));
  put("results.json", render_json(result, options));
  if (!options.plots) {
    staged.commit();
    return written;
  }
  // One plot per column of the main table (Mean, then each category), one line per run.
  const ResultTable& main = result.tables.front();
  std::vector<int> columns{-1};
  if (options.plots_per_category)
    for (int c = 0; c < static_cast<int>(result.categories.size()); ++c) columns.push_back(c);
  // Rendering dominates (about 25 ms a plot): render in parallel, write in order.
  std::vector<std::string> names(2 * columns.size()), pngs(2 * columns.size());
  tbb::parallel_for(std::size_t{0}, columns.size(), [&](std::size_t k) {
    const int c = columns[k];
    std::vector<CurveSeries> success, precision;
    for (const ResultRow& row : main.rows) {
      const bool covered = c < 0 ? row.mean_covered() : static_cast<bool>(row.covered[c]);
      const auto s = covered ? finalize(c < 0 ? row.mean() : row.cells[c]) : std::nullopt;
      if (!s) continue;
      success.push_back({row.label, s->success_curve, s->success});
      precision.push_back({row.label, s->precision_curve, s->precision});
    }
    const std::string name = c < 0 ? "Mean" : result.categories[c];
    long frames = 0;
    if (c < 0)
      for (long f : result.gt_frames) frames += f;
    else
      frames = result.gt_frames[c];
    const std::string suffix = " - " + name + " [" + report::thousands(frames) + " frames]";
    names[2 * k] = "success_" + name + ".png";
    pngs[2 * k] = render_curve_png("Success" + suffix, false, success);
    names[2 * k + 1] = "precision_" + name + ".png";
    pngs[2 * k + 1] = render_curve_png("Precision" + suffix, true, precision);
  });
  for (std::size_t i = 0; i < names.size(); ++i) put(names[i], pngs[i]);
  for (const int m : {kStatic, kMoving}) {
    const std::string motion = motion_name(m);
    put("drift_" + motion + ".png",
        render_xy_png("Median centre error by frame index - " + motion + " tracklets [" +
                          report::thousands(result.drift.tracklets[m]) + "]",
                      "Frame index in the tracklet", "Median centre error [m]", drift_curves(result, m)));
  }
  staged.commit();
  return written;
}

}  // namespace sot::eval

// Markdown and LaTeX tables (paper Table I layout) and the fingerprint header.
#include <sstream>

#include "eval/paper_reference.hpp"
#include "eval/report.hpp"
#include "eval/report_model.hpp"

namespace sot::eval {

using namespace report;

std::vector<std::string> fingerprint_lines(const EvalResult& r, const ReportOptions& options) {
  std::vector<std::string> out;
  out.insert(out.end(), r.protocol_lines.begin(), r.protocol_lines.end());
  std::string counts;
  long frames = 0;
  int tracklets = 0;
  for (std::size_t c = 0; c < r.categories.size(); ++c) {
    counts += (c ? "; " : "") + r.categories[c] + " " + thousands(r.gt_tracklets[c]) + " / " + thousands(r.gt_frames[c]);
    frames += r.gt_frames[c];
    tracklets += r.gt_tracklets[c];
  }
  out.push_back("Evaluated tracklets / frames: " + counts + "; total " + thousands(tracklets) + " / " + thousands(frames));
  out.push_back("Overlap: " + describe(r.config.overlap_mode));
  out.push_back("Error: " + describe(r.config.error_mode));
  out.push_back("Thresholds: " + describe_thresholds());
  out.push_back("First frame: given (ground truth), counted as overlap 1 / error 0; a record for it is accepted and not scored");
  out.push_back(std::string("Missing frames: ") + (r.config.allow_missing ? "counted as overlap 0 / error infinity (--allow-missing)"
                                                                           : "an error"));
  std::string ranges, dens;
  for (const auto& l : range_bucket_labels(r.config.breakdowns.range_edges)) ranges += (ranges.empty() ? "" : ", ") + l;
  for (const auto& l : density_bucket_labels(r.config.breakdowns.density_edges)) dens += (dens.empty() ? "" : ", ") + l;
  out.push_back("Breakdowns: initial range " + ranges + "; GT box points " + dens);
  for (const auto& f : options.inputs) out.push_back("Predictions: " + f);
  for (const auto& run : r.runs) {
    std::string vars;
    if (run.vars)
      for (const auto& [k, v] : *run.vars) vars += (vars.empty() ? "" : ", ") + k + "=" + v;
    out.push_back("Run " + run.key.label() + ": " + thousands(run.records) + " records" +
                  (vars.empty() ? "" : " (" + vars + ")") +
                  (run.missing_frames ? ", " + thousands(run.missing_frames) + " missing frames" : ""));
  }
  if (options.paper_reference) {
    const auto& p = paper_tables();
    std::string check;
    for (std::size_t c = 0; c < r.categories.size(); ++c) {
      const auto it = p.table1_frames.find(r.categories[c]);
      if (it == p.table1_frames.end()) continue;
      check += (check.empty() ? "" : "; ") + r.categories[c] + " ours " + thousands(r.gt_frames[c]) + " vs paper " +
               thousands(it->second) + (it->second == r.gt_frames[c] ? " (same)" : " (DIFFERENT)");
    }
    out.push_back("Paper reference (configs/paper_tables.json): frames " + check);
    static const char* const kRoman[] = {"I", "III", "VI"};
    out.push_back(std::string("Paper rows of the main table: Table ") + kRoman[static_cast<int>(options.paper_table)] +
                  "; range table: Table IV; variables strategy / resolution: Tables II / V");
    std::string names;
    for (const auto& [run, row] : options.paper_names) names += (names.empty() ? "" : "; ") + run + " = " + row;
    if (!names.empty()) out.push_back("Paper names: " + names);
    std::string odd;
    for (const auto& s : paper_mean_inconsistencies(p)) odd += (odd.empty() ? "" : "; ") + s;
    if (!odd.empty()) out.push_back("Paper check: Means that are not the frame-weighted mean of their categories: " + odd);
  }
  return out;
}

namespace {

std::string md_cell_number(const std::optional<double>& v, Mark m) {
  const std::string s = fixed2(v);
  if (m == Mark::best) return "**" + s + "**";
  if (m == Mark::second) return "<u>" + s + "</u>";
  return s;
}

std::string md_value(const DisplayRow& row, const Value& v) {
  if (row.kind == RowKind::diff) return signed2(v.success) + " / " + signed2(v.precision);
  return md_cell_number(v.success, v.success_mark) + " / " + md_cell_number(v.precision, v.precision_mark);
}

std::string latex_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': case '%': case '$': case '#': case '_': case '{': case '}': out += '\\'; out += c; break;
      case '~': out += "\\textasciitilde{}"; break;
      case '^': out += "\\textasciicircum{}"; break;
      case '\\': out += "\\textbackslash{}"; break;
      case '<': out += "$<$"; break;
      case '>': out += "$>$"; break;
      default: out += c;
    }
  }
  return out;
}

std::string tex_number(const std::optional<double>& v, Mark m) {
  const std::string s = fixed2(v);
  if (m == Mark::best) return "\\textbf{" + s + "}";
  if (m == Mark::second) return "\\underline{" + s + "}";
  return s;
}

bool is_var_table(const DisplayTable& t) { return t.kind == TableKind::variable; }

}  // namespace

std::string render_markdown(const EvalResult& r, const ReportOptions& options) {
  std::ostringstream o;
  o << "# " << (options.title.empty() ? "OPE evaluation (Success / Precision)" : md_escape(options.title))
    << "\n\n## Protocol fingerprint\n\n";
  for (const auto& l : fingerprint_lines(r, options)) o << "- " << md_escape(l) << "\n";
  if (!r.notes.empty()) {
    o << "\n## Notes\n\n";
    for (const auto& n : r.notes) o << "- " << md_escape(n) << "\n";
  }
  for (const DisplayTable& t : build_tables(r, options)) {
    o << "\n## " << md_escape(t.title) << "\n\n";
    const bool main = t.kind == TableKind::main;
    o << "| " << (is_var_table(t) ? md_escape(t.bucket_header) : "Tracker");
    if (!main && !is_var_table(t)) o << " | " << md_escape(t.bucket_header);
    if (is_var_table(t)) o << " | Runs";
    if (!main) o << " | Frames";
    for (std::size_t c = 0; c < t.columns.size(); ++c)
      o << " | " << t.columns[c] << (main ? " [" + thousands(t.column_frames[c]) + "]" : "");
    o << " |\n|";
    const std::size_t lead = main ? 1 : (is_var_table(t) ? 3 : 3);
    for (std::size_t c = 0; c < lead; ++c) o << " --- |";
    for (std::size_t c = 0; c < t.columns.size(); ++c) o << " :---: |";
    o << "\n";
    for (const DisplayRow& row : t.rows) {
      std::string label = md_escape(row.label);
      if (row.kind != RowKind::ours) label.insert(0, "&nbsp;&nbsp;");
      else if (row.floor) label = std::string(1, '*').append(label).append(1, '*');
      if (is_var_table(t) && row.kind == RowKind::ours) o << "| " << md_escape(row.bucket) << " | " << md_escape(row.note);
      else if (is_var_table(t)) o << "| | " << label;
      else o << "| " << label;
      if (!main && !is_var_table(t)) o << " | " << (row.kind == RowKind::ours ? md_escape(row.bucket) : "");
      if (!main) o << " | " << (row.kind == RowKind::ours ? thousands(row.frames) : "");
      for (const Value& v : row.values) o << " | " << md_value(row, v);
      o << " |\n";
    }
  }
  o << "\nBold: best, underlined: second best (per column, among our rows" << " of the same bucket)";
  if (r.config.floors) o << "; rows in italics are the floor rows (from the ground truth, never marked)";
  o << ".\n";
  o << render_drift_markdown(r);
  return o.str();
}

std::string render_latex(const EvalResult& r, const ReportOptions& options) {
  std::ostringstream o;
  o << "% " << (options.title.empty() ? "OPE evaluation (Success / Precision)" : options.title)
    << ", generated by sotbench. Needs \\usepackage{booktabs}.\n";
  o << "% Protocol fingerprint:\n";
  for (const auto& l : fingerprint_lines(r, options)) o << "%   " << l << "\n";
  for (const auto& n : r.notes) o << "% Note: " << n << "\n";
  for (const DisplayTable& t : build_tables(r, options)) {
    const bool main = t.kind == TableKind::main, var = is_var_table(t);
    const int lead = main ? 1 : 2;
    o << "\n\\begin{table*}[t]\n\\centering\n\\caption{" << latex_escape(t.title)
      << ". \\textit{Success} / \\textit{Precision}. \\textbf{Bold} and \\underline{underline} denote the best result and "
         "the second-best one.}\n";
    o << "\\begin{tabular}{" << std::string(static_cast<std::size_t>(lead), 'l') << "|"
      << std::string(t.columns.size() - 1, 'c') << "|c}\n\\toprule\n";
    o << (var ? latex_escape(t.bucket_header) + " & Runs" : main ? std::string("Tracker") : "Tracker & " + latex_escape(t.bucket_header));
    for (std::size_t c = 0; c < t.columns.size(); ++c)
      o << " & " << t.columns[c] << (main ? " [" + thousands(t.column_frames[c]) + "]" : "");
    o << " \\\\\n\\midrule\n";
    std::string last_bucket = t.rows.empty() ? "" : t.rows.front().bucket;
    bool last_floor = false;
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      const DisplayRow& row = t.rows[i];
      const bool new_bucket = !main && !var && row.bucket != last_bucket;
      // The floor rows are a block of their own (after the runs of their bucket).
      if (new_bucket || (i > 0 && row.floor && !last_floor)) o << "\\midrule\n";
      last_bucket = row.bucket;
      last_floor = row.floor;
      if (var) {
        if (row.kind == RowKind::ours) o << latex_escape(row.bucket) << " & " << latex_escape(row.note);
        else o << " & \\quad " << latex_escape(row.label);
      } else {
        if (row.kind != RowKind::ours) o << "\\quad " << latex_escape(row.label);
        else if (row.floor) o << "\\textit{" << latex_escape(row.label) << "}";
        else o << latex_escape(row.label);
        if (!main) o << " & " << (row.kind == RowKind::ours ? latex_escape(row.bucket) : "");
      }
      for (const Value& v : row.values) {
        if (row.kind == RowKind::diff) o << " & " << signed2(v.success) << " / " << signed2(v.precision);
        else o << " & " << tex_number(v.success, v.success_mark) << " / " << tex_number(v.precision, v.precision_mark);
      }
      o << " \\\\\n";
    }
    o << "\\bottomrule\n\\end{tabular}\n\\end{table*}\n";
  }
  return o.str();
}

}  // namespace sot::eval

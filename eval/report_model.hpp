#pragma once
// What the table renderers share: every table of a result as display rows (ours, the paper's,
// the difference), columns = categories then Mean, with the best / second-best marks.
#include <optional>
#include <string>
#include <vector>

#include "eval/evaluate.hpp"
#include "eval/report.hpp"

#include <nlohmann/json.hpp>

namespace sot::eval::report {

enum class RowKind { ours, paper, diff };
enum class Mark { none, best, second };

struct Value {
  std::optional<double> success, precision;
  long frames = 0;                   ///< ours only
  Mark success_mark = Mark::none, precision_mark = Mark::none;
  std::optional<OpeScores> scores;   ///< ours only: curves
};

struct DisplayRow {
  RowKind kind = RowKind::ours;
  std::string label;
  std::string tracker, variant;  ///< ours rows of a run
  std::string bucket;
  std::string note;
  long frames = 0;               ///< pooled frames of the row (ours)
  bool floor = false;            ///< a floor row (eval/floors.hpp): shown apart, never marked
  std::vector<Value> values;     ///< categories..., Mean
};

struct DisplayTable {
  std::string id, title, bucket_header;
  TableKind kind = TableKind::main;
  std::vector<std::string> columns;      ///< category names then "Mean"
  std::vector<long> column_frames;       ///< GT frames per column (main table header)
  std::vector<DisplayRow> rows;
};

std::vector<DisplayTable> build_tables(const EvalResult& result, const ReportOptions& options);

/// The "drift" object of results.json (report_drift.cpp).
nlohmann::ordered_json drift_json(const EvalResult& result);

/// "64,159"
std::string thousands(long n);
/// "55.85", or "-" when absent.
std::string fixed2(const std::optional<double>& v);
/// "+0.73" / "-1.20"
std::string signed2(const std::optional<double>& v);
/// Every digit a CSV or JSON reader needs ("%.10g"), or "" when absent.
std::string number10(const std::optional<double>& v);
/// A CSV field, quoted when it holds a comma, a quote or a newline.
std::string csv_field(const std::string& s);
/// Markdown text with its table and emphasis characters escaped ("< 30 m" stays as it is).
std::string md_escape(const std::string& s);

}  // namespace sot::eval::report

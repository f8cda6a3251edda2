#include "src/app/eval_summary.hpp"

#include <cstdio>

namespace sot::app {

void print_eval_summary(std::ostream& out, const eval::EvalResult& result, const eval::ReportOptions& report) {
  for (const auto& line : eval::fingerprint_lines(result, report)) out << line << "\n";
  for (const auto& note : result.notes) out << "note: " << note << "\n";
  for (const auto& row : result.tables.front().rows) {
    out << row.label << ":";
    for (std::size_t c = 0; c < row.cells.size(); ++c) {
      const auto s = row.covered[c] ? eval::finalize(row.cells[c]) : std::nullopt;
      char buf[64];
      if (s) std::snprintf(buf, sizeof buf, " %s %.2f / %.2f", result.categories[c].c_str(), s->success, s->precision);
      else std::snprintf(buf, sizeof buf, " %s - / -", result.categories[c].c_str());
      out << buf;
    }
    const auto m = row.mean_covered() ? eval::finalize(row.mean()) : std::nullopt;
    char buf[64];
    if (m) std::snprintf(buf, sizeof buf, " | Mean %.2f / %.2f", m->success, m->precision);
    else std::snprintf(buf, sizeof buf, " | Mean - / -");
    out << buf << "\n";
  }
}

}  // namespace sot::app

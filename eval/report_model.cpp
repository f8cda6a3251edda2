#include "eval/report_model.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "src/contracts/protocol.hpp"
#include "eval/paper_reference.hpp"

namespace sot::eval::report {

std::string thousands(long n) {
  std::string digits = std::to_string(n < 0 ? -n : n), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return n < 0 ? "-" + out : out;
}

std::string fixed2(const std::optional<double>& v) {
  if (!v) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", *v);
  return buf;
}

std::string signed2(const std::optional<double>& v) {
  if (!v) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.2f", *v);
  return buf;
}

std::string number10(const std::optional<double>& v) {
  if (!v) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", *v);
  return buf;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string md_escape(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    // '<' only starts an HTML tag before a letter or '/'; "< 30 m" stays readable.
    const bool tag = c == '<' && i + 1 < s.size() && (std::isalpha(static_cast<unsigned char>(s[i + 1])) || s[i + 1] == '/');
    if (c == '|' || c == '*' || c == '_' || tag) out += '\\';
    out += c;
  }
  return out;
}

namespace {

Value ours_value(const OpeCounts& counts, bool covered) {
  Value v;
  v.frames = counts.frames;
  if (!covered) return v;
  v.scores = finalize(counts);
  if (v.scores) {
    v.success = v.scores->success;
    v.precision = v.scores->precision;
  }
  return v;
}

std::optional<double> minus(const std::optional<double>& a, const std::optional<double>& b) {
  if (!a || !b) return std::nullopt;
  // Differences of the numbers as shown (two decimals), so the table adds up.
  return std::round(*a * 100) / 100 - std::round(*b * 100) / 100;
}

// Best and second-best (of the values as shown) among the ours rows of each group; floor rows are
// references, not competitors: never marked, and not counted.
void mark(DisplayTable& t) {
  std::vector<std::string> groups;
  for (const auto& r : t.rows)
    if (r.kind == RowKind::ours && !r.floor && std::find(groups.begin(), groups.end(), r.bucket) == groups.end())
      groups.push_back(r.bucket);
  for (const auto& g : groups) {
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      for (int metric = 0; metric < 2; ++metric) {
        std::vector<double> shown;
        for (const auto& r : t.rows) {
          if (r.kind != RowKind::ours || r.floor || r.bucket != g) continue;
          const auto& v = metric == 0 ? r.values[c].success : r.values[c].precision;
          if (v) shown.push_back(std::round(*v * 100) / 100);
        }
        std::sort(shown.begin(), shown.end(), std::greater<>());
        shown.erase(std::unique(shown.begin(), shown.end()), shown.end());
        if (shown.size() < 2) continue;  // one row, or all tied: nothing to single out
        for (auto& r : t.rows) {
          if (r.kind != RowKind::ours || r.floor || r.bucket != g) continue;
          auto& val = r.values[c];
          const auto& v = metric == 0 ? val.success : val.precision;
          if (!v) continue;
          const double s = std::round(*v * 100) / 100;
          Mark m = s == shown[0] ? Mark::best : (shown.size() > 1 && s == shown[1] ? Mark::second : Mark::none);
          (metric == 0 ? val.success_mark : val.precision_mark) = m;
        }
      }
    }
  }
}

DisplayRow paper_row(const PaperRow& p, const std::vector<std::string>& columns, const std::string& bucket) {
  DisplayRow row;
  row.kind = RowKind::paper;
  row.label = "paper: " + p.tracker + (p.range.empty() ? "" : " " + p.range);
  row.bucket = bucket;
  for (const auto& c : columns) {
    Value v;
    const auto it = p.results.find(c);
    if (it != p.results.end() && it->second) {
      v.success = it->second->success;
      v.precision = it->second->precision;
    }
    row.values.push_back(v);
  }
  return row;
}

DisplayRow diff_row(const DisplayRow& ours, const DisplayRow& paper) {
  DisplayRow row;
  row.kind = RowKind::diff;
  row.label = "difference (ours - paper)";
  row.bucket = ours.bucket;
  for (std::size_t c = 0; c < ours.values.size(); ++c) {
    Value v;
    v.success = minus(ours.values[c].success, paper.values[c].success);
    v.precision = minus(ours.values[c].precision, paper.values[c].precision);
    row.values.push_back(v);
  }
  return row;
}

}  // namespace

std::vector<DisplayTable> build_tables(const EvalResult& result, const ReportOptions& options) {
  std::vector<DisplayTable> out;
  const PaperTables* paper = options.paper_reference ? &paper_tables() : nullptr;
  for (const ResultTable& t : result.tables) {
    DisplayTable d;
    d.id = t.id;
    d.kind = t.kind;
    d.title = t.title;
    d.bucket_header = t.bucket_header;
    d.columns = result.categories;
    d.columns.push_back("Mean");
    long total = 0;
    for (long f : result.gt_frames) total += f;
    d.column_frames = result.gt_frames;
    d.column_frames.push_back(total);
    for (const ResultRow& r : t.rows) {
      DisplayRow row;
      row.label = r.label;
      row.bucket = r.bucket;
      row.note = r.note;
      row.floor = r.floor;
      if (r.run >= 0) {
        row.tracker = result.runs[r.run].key.tracker;
        row.variant = result.runs[r.run].key.variant;
      }
      for (std::size_t c = 0; c < r.cells.size(); ++c) row.values.push_back(ours_value(r.cells[c], r.covered[c]));
      const OpeCounts mean = r.mean();
      row.values.push_back(ours_value(mean, r.mean_covered()));
      row.frames = mean.frames;
      d.rows.push_back(std::move(row));
      if (paper && r.run < 0 && t.kind == TableKind::variable) {
        if (const PaperRow* p = find_paper_var_row(*paper, t.variable, r.bucket)) {
          DisplayRow pr = paper_row(*p, d.columns, r.bucket);
          pr.label = "paper: " + t.variable + " " + p->range;
          DisplayRow dr = diff_row(d.rows.back(), pr);
          d.rows.push_back(std::move(pr));
          d.rows.push_back(std::move(dr));
        }
      }
      if (!paper || r.run < 0 || r.floor) continue;
      // The paper's row for this run (options.paper_table: Table I, III or VI; Table IV for the
      // range buckets, by the matched row's tracker name).
      const RunKey& key = result.runs[r.run].key;
      const PaperRow* p = find_paper_run_row(*paper, options.paper_table, key.tracker, key.variant, options.paper_names);
      const PaperRow* extra = nullptr;  // Table III's Bicycle numbers beside Table I's
      const bool by_range = t.breakdown && t.breakdown->paper == PaperTable::by_initial_range;
      if (p && t.kind == TableKind::main && options.paper_table == PaperMainTable::table1)
        extra = find_paper_small_objects_row(*paper, p->tracker);
      if (p && by_range) p = find_paper_range_row(*paper, p->tracker, r.bucket);
      else if (p && t.kind != TableKind::main) p = nullptr;
      if (!p) continue;
      DisplayRow pr = paper_row(*p, d.columns, r.bucket);
      // The paper's Mean pools Table I's five categories: show it only over the same columns, all
      // with frames.
      if (result.categories != contracts::protocol_names().table1_categories ||
          std::find(result.gt_frames.begin(), result.gt_frames.end(), 0L) != result.gt_frames.end())
        pr.values.back() = Value{};
      if (extra) {
        for (std::size_t c = 0; c < d.columns.size(); ++c) {
          const auto it = extra->results.find(d.columns[c]);
          if (pr.values[c].success || it == extra->results.end() || !it->second) continue;
          pr.values[c].success = it->second->success;
          pr.values[c].precision = it->second->precision;
        }
      }
      DisplayRow dr = diff_row(d.rows.back(), pr);
      d.rows.push_back(std::move(pr));
      d.rows.push_back(std::move(dr));
    }
    // Bucket tables list rows grouped by bucket, then run.
    if (t.kind == TableKind::breakdown) {
      std::vector<std::string> order;
      for (const auto& r : d.rows)
        if (std::find(order.begin(), order.end(), r.bucket) == order.end()) order.push_back(r.bucket);
      std::stable_sort(d.rows.begin(), d.rows.end(), [&](const DisplayRow& a, const DisplayRow& b) {
        return std::find(order.begin(), order.end(), a.bucket) < std::find(order.begin(), order.end(), b.bucket);
      });
    }
    mark(d);
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace sot::eval::report

// CSV and JSON with every number.
#include <algorithm>
#include <cstdio>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "eval/report.hpp"
#include "eval/report_model.hpp"

namespace sot::eval {

using namespace report;

namespace {

std::string num(const std::optional<double>& v) { return number10(v); }

void csv_header_comments(std::ostringstream& o, const EvalResult& r, const ReportOptions& options) {
  o << "# OPE evaluation by sotbench eval; lines starting with # are the protocol fingerprint\n";
  for (const auto& l : fingerprint_lines(r, options)) o << "# " << l << "\n";
  for (const auto& n : r.notes) o << "# Note: " << n << "\n";
}

const char* kind_name(RowKind k) { return k == RowKind::ours ? "ours" : k == RowKind::paper ? "paper" : "difference"; }
// A floor row (eval/floors.hpp) is "floor", not "ours".
const char* kind_name(const DisplayRow& row) { return row.floor && row.kind == RowKind::ours ? "floor" : kind_name(row.kind); }

nlohmann::ordered_json curve_json(const Curve& c) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (double v : c) a.push_back(v);
  return a;
}

// The rows of r.tracklets (run-major: every tracklet of run 0, then of run 1, ...) in tracklet-major
// order: by the tracklet's first appearance, then by run.
std::vector<std::size_t> tracklet_major(const EvalResult& r) {
  std::unordered_map<std::string, std::size_t> first;
  std::vector<std::size_t> tracklet(r.tracklets.rows.size());
  for (std::size_t i = 0; i < r.tracklets.rows.size(); ++i)
    tracklet[i] = first.try_emplace(r.tracklets.rows[i].bucket, first.size()).first->second;
  std::vector<std::size_t> order(r.tracklets.rows.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return tracklet[a] < tracklet[b]; });
  return order;
}

// Like dump(1), but an array of numbers (a curve, the thresholds) stays on one line: a quarter
// smaller, and each curve reads as one row.
void dump_report_json(const nlohmann::ordered_json& v, int depth, std::string& out) {
  const auto newline = [&out](int d) {
    out += '\n';
    out.append(static_cast<std::size_t>(d), ' ');
  };
  if (v.is_object() && !v.empty()) {
    out += '{';
    bool first = true;
    for (const auto& item : v.items()) {
      if (!first) out += ',';
      first = false;
      newline(depth + 1);
      out += nlohmann::ordered_json(item.key()).dump();
      out += ": ";
      dump_report_json(item.value(), depth + 1, out);
    }
    newline(depth);
    out += '}';
  } else if (v.is_array() && !v.empty()) {
    const bool flat = std::none_of(v.begin(), v.end(), [](const nlohmann::ordered_json& x) { return !x.is_number() && !x.is_null(); });
    out += '[';
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i > 0) out += flat ? ", " : ",";
      if (!flat) newline(depth + 1);
      dump_report_json(v[i], depth + 1, out);
    }
    if (!flat) newline(depth);
    out += ']';
  } else {
    out += v.dump();
  }
}

std::string dump_report_json(const nlohmann::ordered_json& j) {
  std::string out;
  dump_report_json(j, 0, out);
  return out + "\n";
}

nlohmann::ordered_json opt(const std::optional<double>& v) { return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(); }

}  // namespace

std::string render_csv(const EvalResult& r, const ReportOptions& options) {
  std::ostringstream o;
  csv_header_comments(o, r, options);
  o << "table,kind,row,tracker,variant,bucket,category,frames,success,precision";
  for (int i = 0; i < kNumThresholds; ++i) o << ",success_at_" << num(overlap_thresholds()[i]);
  for (int i = 0; i < kNumThresholds; ++i) o << ",precision_at_" << num(error_thresholds()[i]) << "m";
  o << "\n";
  for (const DisplayTable& t : build_tables(r, options)) {
    for (const DisplayRow& row : t.rows) {
      for (std::size_t c = 0; c < t.columns.size(); ++c) {
        const Value& v = row.values[c];
        o << csv_field(t.id) << "," << kind_name(row) << "," << csv_field(row.label) << "," << csv_field(row.tracker)
          << "," << csv_field(row.variant) << "," << csv_field(row.bucket) << "," << csv_field(t.columns[c]) << ","
          << (row.kind == RowKind::ours ? std::to_string(v.frames) : "") << "," << num(v.success) << ","
          << num(v.precision);
        for (int i = 0; i < kNumThresholds; ++i) o << "," << (v.scores ? num(v.scores->success_curve[i]) : "");
        for (int i = 0; i < kNumThresholds; ++i) o << "," << (v.scores ? num(v.scores->precision_curve[i]) : "");
        o << "\n";
      }
    }
  }
  return o.str();
}

std::string render_tracklets_csv(const EvalResult& r, const ReportOptions& options) {
  std::ostringstream o;
  csv_header_comments(o, r, options);
  o << "tracker,variant,tracklet_token,category,scene,initial_range_m,frames,success,precision\n";
  for (const std::size_t i : tracklet_major(r)) {
    const ResultRow& row = r.tracklets.rows[i];
    const RunSummary& run = r.runs[row.run];
    std::size_t c = 0;
    while (c < row.covered.size() && !row.covered[c]) ++c;
    const auto s = finalize(row.cells[c]);
    o << csv_field(run.key.tracker) << "," << csv_field(run.key.variant) << "," << row.bucket << ","
      << csv_field(r.categories[c]) << "," << csv_field(r.tracklet_scene[i]) << "," << num(r.tracklet_range[i]) << ","
      << row.cells[c].frames << "," << (s ? num(s->success) : "") << "," << (s ? num(s->precision) : "") << "\n";
  }
  return o.str();
}

std::string render_json(const EvalResult& r, const ReportOptions& options) {
  nlohmann::ordered_json j;
  j["protocol"] = fingerprint_lines(r, options);
  j["config"] = {{"overlap_mode", std::string(to_string(r.config.overlap_mode))},
                 {"error_mode", std::string(to_string(r.config.error_mode))},
                 {"overlap_thresholds", curve_json(overlap_thresholds())},
                 {"error_thresholds_m", curve_json(error_thresholds())},
                 {"range_edges_m", r.config.breakdowns.range_edges},
                 {"density_edges_points", r.config.breakdowns.density_edges},
                 {"allow_missing", r.config.allow_missing},
                 {"floors", r.config.floors},
                 {"paper_reference", options.paper_reference},
                 {"paper_table", paper_main_table_name(options.paper_table)},
                 {"paper_names", options.paper_names},
                 {"title", options.title}};
  nlohmann::ordered_json cats = nlohmann::ordered_json::array();
  for (std::size_t c = 0; c < r.categories.size(); ++c)
    cats.push_back({{"category", r.categories[c]}, {"tracklets", r.gt_tracklets[c]}, {"frames", r.gt_frames[c]}});
  j["categories"] = cats;
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  for (const auto& run : r.runs) {
    nlohmann::ordered_json x = {{"tracker", run.key.tracker}, {"variant", run.key.variant}, {"files", run.files},
                                {"records", run.records}, {"first_frame_records", run.first_frame_records},
                                {"missing_frames", run.missing_frames}, {"cue_point_frames", run.cue_point_frames},
                                {"floor", run.floor}};
    nlohmann::ordered_json covered = nlohmann::ordered_json::object();
    for (std::size_t c = 0; c < r.categories.size(); ++c) covered[r.categories[c]] = static_cast<bool>(run.covered[c]);
    x["covered"] = covered;
    if (run.vars) {
      nlohmann::ordered_json vars = nlohmann::ordered_json::object();
      for (const auto& [k, v] : *run.vars) vars[k] = v;
      x["vars"] = vars;
    }
    runs.push_back(x);
  }
  j["runs"] = runs;
  nlohmann::ordered_json tables = nlohmann::ordered_json::array();
  for (const DisplayTable& t : build_tables(r, options)) {
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    for (const DisplayRow& row : t.rows) {
      nlohmann::ordered_json cells = nlohmann::ordered_json::object();
      for (std::size_t c = 0; c < t.columns.size(); ++c) {
        const Value& v = row.values[c];
        nlohmann::ordered_json cell = {{"success", opt(v.success)}, {"precision", opt(v.precision)}};
        if (row.kind == RowKind::ours) {
          cell["frames"] = v.frames;
          if (v.scores) {
            cell["success_curve"] = curve_json(v.scores->success_curve);
            cell["precision_curve"] = curve_json(v.scores->precision_curve);
          }
        }
        cells[t.columns[c]] = cell;
      }
      rows.push_back({{"kind", kind_name(row)}, {"label", row.label}, {"tracker", row.tracker},
                      {"variant", row.variant}, {"bucket", row.bucket}, {"note", row.note}, {"cells", cells}});
    }
    tables.push_back({{"id", t.id}, {"title", t.title}, {"bucket", t.bucket_header}, {"rows", rows}});
  }
  j["tables"] = tables;
  if (options.json_tracklets) {
    nlohmann::ordered_json tracklets = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < r.tracklets.rows.size(); ++i) {
      const ResultRow& row = r.tracklets.rows[i];
      std::size_t c = 0;
      while (c < row.covered.size() && !row.covered[c]) ++c;
      const auto s = finalize(row.cells[c]);
      tracklets.push_back({{"tracker", r.runs[row.run].key.tracker}, {"variant", r.runs[row.run].key.variant},
                           {"tracklet_token", row.bucket}, {"category", r.categories[c]}, {"scene", r.tracklet_scene[i]},
                           {"initial_range_m", r.tracklet_range[i]}, {"frames", row.cells[c].frames},
                           {"success", s ? nlohmann::ordered_json(s->success) : nlohmann::ordered_json()},
                           {"precision", s ? nlohmann::ordered_json(s->precision) : nlohmann::ordered_json()}});
    }
    j["tracklets"] = tracklets;
  }
  j["drift"] = drift_json(r);
  j["notes"] = r.notes;
  return dump_report_json(j);
}

}  // namespace sot::eval

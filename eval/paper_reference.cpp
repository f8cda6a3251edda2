#include "eval/paper_reference.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "src/contracts/protocol.hpp"
#include "eval/paper_tables_embedded.hpp"
#include "src/contracts/records.hpp"
#include "src/core/error.hpp"
#include "src/core/params.hpp"

namespace sot::eval {
namespace {

using ParamValue = params::Value;  // not "Value": report_model.hpp has one (unity builds share a namespace)

// A row's results: category (or "Mean") -> null or {success, precision} in 0..100.
std::map<std::string, std::optional<PaperScore>> read_results(const ParamValue& v) {
  std::vector<std::string> known = contracts::protocol_names().tracking_categories;
  known.push_back("Mean");
  v.allow_only(known);
  std::map<std::string, std::optional<PaperScore>> out;
  for (const auto& [cat, score] : v.members()) {
    if (cat == "about" || cat == "comment") continue;
    if (score.json().is_null()) {
      out[cat] = std::nullopt;
      continue;
    }
    score.allow_only({"success", "precision"});
    out[cat] = PaperScore{score.get<double>("success", params::Range::between(0, 100)),
                          score.get<double>("precision", params::Range::between(0, 100))};
  }
  return out;
}

// The rows of one table; `label` is the key naming a row ("tracker", or the experiment variable).
std::vector<PaperRow> read_rows(const ParamValue& table, const std::string& label, const std::vector<std::string>& extra_keys) {
  table.allow_only({"rows", "frames", "note"});
  std::vector<std::string> keys = {label, "results"};
  keys.insert(keys.end(), extra_keys.begin(), extra_keys.end());
  std::vector<PaperRow> rows;
  for (const ParamValue& row : table.at("rows").elements()) {
    row.allow_only(keys);
    PaperRow r;
    const ParamValue name = row.at(label);
    if (label == "tracker") r.tracker = name.as<std::string>(params::Check::non_empty());
    else r.range = name.json().is_string() ? name.as<std::string>() : std::to_string(name.as<long>());
    for (const auto& key : extra_keys) {
      const auto v = row.find(key);
      if (!v) continue;
      std::string& field = key == "venue" ? r.venue : key == "modality" ? r.modality : r.range;
      field = v->as<std::string>();
    }
    r.results = read_results(row.at("results"));
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace

PaperTables parse_paper_tables(std::string_view json, const std::string& file) {
  const nlohmann::json j = params::parse(json, file);
  const ParamValue root(j, file);
  PaperTables t;
  const ParamValue t1 = root.at("table1_main");
  for (const auto& [cat, n] : t1.at("frames").members()) t.table1_frames[cat] = n.as<long>(params::Range::at_least(0));
  t.table1 = read_rows(t1, "tracker", {"venue", "modality"});
  const ParamValue fig1 = root.at("figure1_point_statistics");
  t.figure1.raw_below_50 = fig1.at("raw").at("lt50").as<double>(params::Range::between(0, 1));
  t.figure1.raw_above_300 = fig1.at("raw").at("gt300").as<double>(params::Range::between(0, 1));
  t.figure1.cues_below_50 = fig1.at("with_virtual_cues").at("lt50").as<double>(params::Range::between(0, 1));
  t.table2 = read_rows(root.at("table2_sampling_strategy"), "strategy", {});
  t.table3 = read_rows(root.at("table3_small_objects"), "tracker", {});
  t.table4 = read_rows(root.at("table4_distance"), "tracker", {"range"});
  t.table5 = read_rows(root.at("table5_resolution"), "resolution", {});
  t.table6 = read_rows(root.at("table6_generalization"), "tracker", {"modality"});
  return t;
}

const PaperTables& paper_tables() {
  static const PaperTables t = parse_paper_tables(kEmbeddedPaperTablesJson, "configs/paper_tables.json (embedded)");
  return t;
}

std::string normalize_name(std::string_view name) {
  std::string out;
  for (const char c : name)
    if (std::isalnum(static_cast<unsigned char>(c))) out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

namespace {
bool row_matches(const std::string& row_name, const std::string& wanted) {
  if (normalize_name(row_name) == wanted) return true;
  const auto paren = row_name.find(" (");
  if (paren == std::string::npos) return false;
  if (normalize_name(row_name.substr(0, paren)) == wanted) return true;
  const auto inner_end = row_name.find_first_of(",)", paren + 2);
  return normalize_name(row_name.substr(paren + 2, inner_end - paren - 2)) == wanted;
}
}  // namespace

const PaperRow* find_paper_row_named(const std::vector<PaperRow>& rows, const std::string& name) {
  const std::string wanted = normalize_name(name);
  if (wanted.empty()) return nullptr;
  for (const auto& row : rows)  // the whole name first: "M2Track + virtual cues" before "M2Track"
    if (normalize_name(row.tracker) == wanted) return &row;
  for (const auto& row : rows)
    if (row_matches(row.tracker, wanted)) return &row;
  return nullptr;
}

const PaperRow* find_paper_row(const PaperTables& tables, const std::string& tracker,
                               const std::map<std::string, std::string>& aliases) {
  const auto alias = aliases.find(tracker);
  return find_paper_row_named(tables.table1, alias == aliases.end() ? tracker : alias->second);
}

std::optional<PaperMainTable> parse_paper_main_table(std::string_view name) {
  for (const PaperMainTable t : {PaperMainTable::table1, PaperMainTable::table3, PaperMainTable::table6})
    if (name == paper_main_table_name(t)) return t;
  return std::nullopt;
}

const char* paper_main_table_name(PaperMainTable table) {
  switch (table) {
    case PaperMainTable::table1: return "table1";
    case PaperMainTable::table3: return "table3";
    case PaperMainTable::table6: return "table6";
  }
  return "table1";
}

const std::vector<PaperRow>& paper_rows(const PaperTables& tables, PaperMainTable table) {
  return table == PaperMainTable::table3 ? tables.table3 : table == PaperMainTable::table6 ? tables.table6 : tables.table1;
}

const PaperRow* find_paper_run_row(const PaperTables& tables, PaperMainTable table, const std::string& tracker,
                                   const std::string& variant, const std::map<std::string, std::string>& aliases) {
  auto alias = aliases.find(contracts::RunKey{tracker, variant}.slash_label());
  if (alias == aliases.end()) alias = aliases.find(tracker);
  return find_paper_row_named(paper_rows(tables, table), alias == aliases.end() ? tracker : alias->second);
}

const PaperRow* find_paper_range_row(const PaperTables& tables, const std::string& paper_tracker,
                                     const std::string& bucket_label) {
  std::string label;
  for (const char c : bucket_label)
    if (c != ' ') label += c;
  for (const auto& row : tables.table4) {
    if (normalize_name(row.tracker) != normalize_name(paper_tracker)) continue;
    std::string range;
    for (const char c : row.range)
      if (c != ' ') range += c;
    if (range == label) return &row;
  }
  return nullptr;
}

std::vector<std::string> paper_mean_inconsistencies(const PaperTables& tables) {
  std::vector<std::string> out;
  for (const auto& row : tables.table1) {
    const auto mean = row.results.find("Mean");
    if (mean == row.results.end() || !mean->second) continue;
    for (int metric = 0; metric < 2; ++metric) {
      double sum = 0;
      long frames = 0;
      bool complete = true;
      for (const auto& [cat, n] : tables.table1_frames) {
        if (cat == "Mean") continue;
        const auto it = row.results.find(cat);
        if (it == row.results.end() || !it->second) {
          complete = false;
          break;
        }
        sum += static_cast<double>(n) * (metric == 0 ? it->second->success : it->second->precision);
        frames += n;
      }
      if (!complete || frames == 0) continue;
      const double weighted = sum / static_cast<double>(frames), given = metric == 0 ? mean->second->success : mean->second->precision;
      if (std::abs(weighted - given) <= 0.01 + 1e-9) continue;
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s %s: Mean %.2f, frame-weighted %.3f", row.tracker.c_str(),
                    metric == 0 ? "success" : "precision", given, weighted);
      out.push_back(buf);
    }
  }
  return out;
}

const PaperRow* find_paper_small_objects_row(const PaperTables& tables, const std::string& paper_tracker) {
  for (const auto& row : tables.table3)
    if (normalize_name(row.tracker) == normalize_name(paper_tracker)) return &row;
  return nullptr;
}

const PaperRow* find_paper_var_row(const PaperTables& tables, const std::string& variable, const std::string& value) {
  const std::vector<PaperRow>* rows = variable == "strategy" ? &tables.table2 : variable == "resolution" ? &tables.table5 : nullptr;
  if (!rows) return nullptr;
  for (const auto& row : *rows)
    if (normalize_name(row.range) == normalize_name(value)) return &row;
  return nullptr;
}

}  // namespace sot::eval

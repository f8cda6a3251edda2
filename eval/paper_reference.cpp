#include "eval/paper_reference.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "eval/paper_tables_embedded.hpp"
#include "src/core/error.hpp"

namespace sot::eval {
namespace {

std::map<std::string, std::optional<PaperScore>> read_results(const nlohmann::json& j, const std::string& file,
                                                              const std::string& where) {
  std::map<std::string, std::optional<PaperScore>> out;
  if (!j.is_object()) throw InputError(file, where, "'results' must be an object");
  for (const auto& [cat, v] : j.items()) {
    if (v.is_null()) {
      out[cat] = std::nullopt;
      continue;
    }
    if (!v.is_object() || !v.contains("success") || !v.contains("precision") || !v["success"].is_number() ||
        !v["precision"].is_number())
      throw InputError(file, where + ".results." + cat, "must be null or {success, precision} numbers");
    out[cat] = PaperScore{v["success"].get<double>(), v["precision"].get<double>()};
  }
  return out;
}

}  // namespace

PaperTables parse_paper_tables(std::string_view json, const std::string& file) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, "", std::string("malformed JSON: ") + e.what());
  }
  PaperTables t;
  try {
    const auto& t1 = j.at("table1_main");
    for (const auto& [cat, n] : t1.at("frames").items()) t.table1_frames[cat] = n.get<long>();
    int i = 0;
    for (const auto& row : t1.at("rows")) {
      const std::string where = "table1_main.rows[" + std::to_string(i++) + "]";
      PaperRow r;
      r.tracker = row.at("tracker").get<std::string>();
      r.venue = row.value("venue", "");
      r.modality = row.value("modality", "");
      r.results = read_results(row.at("results"), file, where);
      t.table1.push_back(std::move(r));
    }
    i = 0;
    for (const auto& row : j.at("table4_distance").at("rows")) {
      const std::string where = "table4_distance.rows[" + std::to_string(i++) + "]";
      PaperRow r;
      r.tracker = row.at("tracker").get<std::string>();
      r.range = row.at("range").get<std::string>();
      r.results = read_results(row.at("results"), file, where);
      t.table4.push_back(std::move(r));
    }
    auto keyed = [&](const char* table, const char* key, std::vector<PaperRow>& out) {
      int k = 0;
      for (const auto& row : j.at(table).at("rows")) {
        const std::string where = std::string(table) + ".rows[" + std::to_string(k++) + "]";
        PaperRow r;
        if (std::string(key) == "tracker") {
          r.tracker = row.at("tracker").get<std::string>();
        } else {
          const auto& v = row.at(key);
          r.range = v.is_string() ? v.get<std::string>() : v.dump();
        }
        r.results = read_results(row.at("results"), file, where);
        out.push_back(std::move(r));
      }
    };
    keyed("table2_sampling_strategy", "strategy", t.table2);
    keyed("table3_small_objects", "tracker", t.table3);
    keyed("table5_resolution", "resolution", t.table5);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, "", std::string("unexpected layout: ") + e.what());
  }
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

const PaperRow* find_paper_row(const PaperTables& tables, const std::string& tracker,
                               const std::map<std::string, std::string>& aliases) {
  const auto alias = aliases.find(tracker);
  const std::string wanted = normalize_name(alias == aliases.end() ? tracker : alias->second);
  if (wanted.empty()) return nullptr;
  for (const auto& row : tables.table1)
    if (row_matches(row.tracker, wanted)) return &row;
  return nullptr;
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
        sum += n * (metric == 0 ? it->second->success : it->second->precision);
        frames += n;
      }
      if (!complete || frames == 0) continue;
      const double weighted = sum / frames, given = metric == 0 ? mean->second->success : mean->second->precision;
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

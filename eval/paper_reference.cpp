#include "eval/paper_reference.hpp"

#include <cctype>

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

}  // namespace sot::eval

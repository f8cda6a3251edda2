#pragma once
// The MVCTrack paper's numbers (configs/paper_tables.json, embedded in the binary), for
// `--reference paper`: tables then show the paper's number, ours and the difference.
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sot::eval {

struct PaperScore {
  double success = 0, precision = 0;
};

struct PaperRow {
  std::string tracker, venue, modality;
  std::string range;                                          ///< table IV rows only: "<30m", ">=30m"
  std::map<std::string, std::optional<PaperScore>> results;   ///< category (and "Mean") -> score; nullopt = "-"
};

struct PaperTables {
  std::map<std::string, long> table1_frames;  ///< category (and "Mean") -> frames in the header
  std::vector<PaperRow> table1;               ///< Table I
  std::vector<PaperRow> table4;               ///< Table IV (distance)
};

/// Parses the tables.json layout. Throws InputError naming `file` and the field on a bad layout.
PaperTables parse_paper_tables(std::string_view json, const std::string& file);
/// The embedded copy of configs/paper_tables.json (parsed once).
const PaperTables& paper_tables();

/// Names compare by their letters and digits only, case-insensitive ("M2Track" = "m2track").
std::string normalize_name(std::string_view name);
/// The Table I row of a tracker: through `aliases` (tracker -> paper row name) first, else a row
/// whose name, name before " (", or first word inside the parentheses matches ("P2P" finds
/// "Baseline (P2P, reimplemented)"). nullptr when none.
const PaperRow* find_paper_row(const PaperTables& tables, const std::string& tracker,
                               const std::map<std::string, std::string>& aliases);
/// The Table IV row of a tracker and range bucket label ("< 30 m" matches "<30m"), or nullptr.
const PaperRow* find_paper_range_row(const PaperTables& tables, const std::string& paper_tracker,
                                     const std::string& bucket_label);

}  // namespace sot::eval

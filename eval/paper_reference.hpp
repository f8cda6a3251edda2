#pragma once
// The MVCTrack paper's numbers (configs/paper_tables.json, embedded in the binary), for
// `--paper`: tables then show the paper's number, ours and the difference.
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
  std::string range;                                          ///< table IV: "<30m", ">=30m"; II: strategy; V: resolution
  std::map<std::string, std::optional<PaperScore>> results;   ///< category (and "Mean") -> score; nullopt = "-"
};

/// Fig. 1: shares of the nuScenes car annotations by LiDAR points.
struct PaperFigure1 {
  double raw_below_50 = 0, raw_above_300 = 0;  ///< raw LiDAR points: < 50, > 300
  double cues_below_50 = 0;                    ///< raw points plus virtual cues: < 50
};

struct PaperTables {
  std::map<std::string, long> table1_frames;  ///< category (and "Mean") -> frames in the header
  PaperFigure1 figure1;                       ///< Fig. 1 (car annotations by points)
  std::vector<PaperRow> table1;               ///< Table I
  std::vector<PaperRow> table2;               ///< Table II (sampling strategy; range = "1", "2", "3")
  std::vector<PaperRow> table3;               ///< Table III (small objects: Pedestrian, Bicycle)
  std::vector<PaperRow> table4;               ///< Table IV (distance)
  std::vector<PaperRow> table5;               ///< Table V (segmentor image resolution; range = "800x450", ...)
  std::vector<PaperRow> table6;               ///< Table VI (generalisation: M2Track, M2Track + virtual cues; Car, Pedestrian)
};

/// The paper table whose rows the main table (rows = runs) is compared with.
enum class PaperMainTable {
  table1,  ///< Table I (the five categories and Mean; Table III's Bicycle in a Bicycle column)
  table3,  ///< Table III (small objects: Pedestrian, Bicycle)
  table6,  ///< Table VI (M2Track with and without virtual cues: Car, Pedestrian)
};
/// "table1", "table3", "table6"; nullopt for another name.
std::optional<PaperMainTable> parse_paper_main_table(std::string_view name);
const char* paper_main_table_name(PaperMainTable table);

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
/// The rows of a main-table choice.
const std::vector<PaperRow>& paper_rows(const PaperTables& tables, PaperMainTable table);
/// The row of `rows` that `name` names (same matching as find_paper_row), or nullptr.
const PaperRow* find_paper_row_named(const std::vector<PaperRow>& rows, const std::string& name);
/// The row of a run (tracker + variant) in `table`: through `aliases` keyed "tracker/variant" first,
/// then "tracker", else the tracker's own name. nullptr when none.
const PaperRow* find_paper_run_row(const PaperTables& tables, PaperMainTable table, const std::string& tracker,
                                   const std::string& variant, const std::map<std::string, std::string>& aliases);
/// The Table IV row of a tracker and range bucket label ("< 30 m" matches "<30m"), or nullptr.
const PaperRow* find_paper_range_row(const PaperTables& tables, const std::string& paper_tracker,
                                     const std::string& bucket_label);

/// Table I rows whose Mean is not the frame-weighted mean of their five categories within rounding
/// (|difference| > 0.01), e.g. "GLT-T precision: Mean 54.33, frame-weighted 54.17".
std::vector<std::string> paper_mean_inconsistencies(const PaperTables& tables);

/// The Table III row of a paper tracker (its Bicycle number), or nullptr.
const PaperRow* find_paper_small_objects_row(const PaperTables& tables, const std::string& paper_tracker);
/// The row of an experiment variable's value: variable "strategy" -> Table II, "resolution" ->
/// Table V (values compared by letters and digits: "1600x900"). nullptr for other variables.
const PaperRow* find_paper_var_row(const PaperTables& tables, const std::string& variable, const std::string& value);

}  // namespace sot::eval

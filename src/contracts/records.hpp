#pragma once
// The stage contract between a tracker run and the evaluation engine: one TrackRecord per
// tracklet frame a tracker predicted, in JSON lines or CSV (formats in src/contracts/README.md).
// The runner writes them (src/runner, predictions.jsonl); `sotbench eval` reads them
// (eval/evaluate.hpp). A record names its tracklet (instance token) and sample, carries the
// predicted box in the global frame (nuScenes convention) and optionally the tracker / variant it
// belongs to (one table row each), experiment variables and the number of points in the GT box
// with cues.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "src/core/box.hpp"
#include "src/core/token.hpp"

namespace sot::contracts {

/// Experiment variables of a record, sorted by name: {"cues", "on"}, {"lambda", "120"}, ...
using VarSet = std::vector<std::pair<std::string, std::string>>;

/// One row of the tables: a tracker, optionally a named variant of it.
struct RunKey {
  std::string tracker;
  std::string variant;
  /// "tracker [variant]": how tables and messages show a run.
  std::string label() const { return variant.empty() ? tracker : tracker + " [" + variant + "]"; }
  /// "tracker/variant": how configs (report.paper_names) and --paper-name name one run.
  std::string slash_label() const { return tracker + "/" + variant; }
  friend auto operator<=>(const RunKey&, const RunKey&) = default;
};

/// Longest variable name or variable value of a record [bytes].
inline constexpr std::size_t kMaxNameBytes = 256;
/// Longest run label [bytes].
inline constexpr std::size_t kMaxLabelBytes = 64;

/// The one rule for run labels, the names of a table row: a record's `tracker` and `variant`, an
/// experiment config's tracker and variant labels. 1 to kMaxLabelBytes bytes, no control byte, none
/// of `" \ / [ ]` (a row prints as "tracker [variant]", a run is named "tracker/variant" in
/// paper_names and render-tracklets --runs), no space at either end. Returns "" for a label that
/// follows it, else what is wrong (for the caller's error, which names where the label was given).
std::string label_problem(std::string_view label);
/// Largest num_points_with_cues accepted (both formats).
inline constexpr long kMaxCuePoints = 100000000;

/// One record as read: runs and variable sets are interned in its TrackRecordSet.
struct TrackRecord {
  int run = 0;                    ///< index into TrackRecordSet::runs
  int vars = 0;                   ///< index into TrackRecordSet::var_sets (0 = no variables)
  Token tracklet, sample;
  Box box;
  int num_points_with_cues = -1;  ///< -1 = not given
  int line = 0;                   ///< 1-based line of the record in its file
};

struct TrackRecordSet {
  std::string file;
  std::vector<RunKey> runs;
  std::vector<VarSet> var_sets{VarSet{}};
  std::vector<TrackRecord> records;
};

/// Reads a records file: `.csv` is CSV, anything else JSON lines. Records without a tracker name
/// take `default_tracker` (the CLI passes the file's stem). Throws InputError naming the file, the
/// line and the field for a malformed line, an unknown or repeated field, a malformed token, a
/// non-finite number, a size <= 0, a rotation that is not a unit quaternion, a name longer than
/// kMaxNameBytes or with a control character, a count outside 0..kMaxCuePoints; and naming the
/// file for a file without any record (empty, blank or header only).
TrackRecordSet read_records(const std::string& path, const std::string& default_tracker);
TrackRecordSet parse_records_jsonl(std::string_view text, const std::string& file, const std::string& default_tracker);
TrackRecordSet parse_records_csv(std::string_view text, const std::string& file, const std::string& default_tracker);

/// What a writer gives for one frame (runs and variables by value).
struct TrackRecordOut {
  RunKey run;
  VarSet vars;
  Token tracklet, sample;
  Box box;
  int num_points_with_cues = -1;  ///< -1 = not given
};

/// One JSON line (numbers in shortest round-trip form, so a box reads back bit for bit), no
/// trailing newline.
std::string format_record_jsonl(const TrackRecordOut& record);
/// The CSV header for records carrying the given variable names (sorted, unique), and one CSV
/// line (quaternion columns, round-trip numbers) under it, no trailing newline. A record's
/// variables must be among the header's.
std::string csv_header(const std::vector<std::string>& var_names);
std::string format_record_csv(const TrackRecordOut& record, const std::vector<std::string>& var_names);

}  // namespace sot::contracts

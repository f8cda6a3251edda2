#pragma once
// Saved tracker predictions: one record per tracklet frame, in JSON lines or CSV (formats in
// eval/README.md). A record names its tracklet (instance token) and sample, carries the predicted
// box in the global frame (nuScenes convention) and optionally the tracker / variant it belongs to
// (one table row each), experiment variables and the number of points in the GT box with cues.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "src/core/box.hpp"
#include "src/core/token.hpp"

namespace sot::eval {

/// Experiment variables of a record, sorted by name: {"cues", "on"}, {"lambda", "120"}, ...
using VarSet = std::vector<std::pair<std::string, std::string>>;

/// One row of the tables: a tracker, optionally a named variant of it.
struct RunKey {
  std::string tracker;
  std::string variant;
  std::string label() const { return variant.empty() ? tracker : tracker + " [" + variant + "]"; }
  friend auto operator<=>(const RunKey&, const RunKey&) = default;
};

struct PredictionRecord {
  int run = 0;                    ///< index into PredictionSet::runs
  int vars = 0;                   ///< index into PredictionSet::var_sets (0 = no variables)
  Token tracklet, sample;
  Box box;
  int num_points_with_cues = -1;  ///< -1 = not given
  int line = 0;                   ///< 1-based line of the record in its file
};

struct PredictionSet {
  std::string file;
  std::vector<RunKey> runs;
  std::vector<VarSet> var_sets{VarSet{}};
  std::vector<PredictionRecord> records;
};

/// Reads a predictions file: `.csv` is CSV, anything else JSON lines. Records without a tracker
/// name take `default_tracker` (the CLI passes the file's stem). Throws InputError naming the file,
/// the line and the field for a malformed line, an unknown or repeated field, a malformed token,
/// a non-finite number, a size <= 0 or a rotation that is not a unit quaternion.
PredictionSet read_predictions(const std::string& path, const std::string& default_tracker);
PredictionSet parse_predictions_jsonl(std::string_view text, const std::string& file, const std::string& default_tracker);
PredictionSet parse_predictions_csv(std::string_view text, const std::string& file, const std::string& default_tracker);

/// One JSON line for a record (numbers with round-trip precision), no trailing newline. Used by
/// tests, benchmarks and tools that export predictions.
std::string format_prediction_jsonl(const RunKey& run, const VarSet& vars, const Token& tracklet, const Token& sample,
                                    const Box& box, int num_points_with_cues = -1);

}  // namespace sot::eval

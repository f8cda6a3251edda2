#pragma once
// The OPE evaluation engine: matches prediction records to ground-truth frames, scores every
// frame (overlap, error), and accumulates the frames into the tables of a report. Every table,
// per tracklet, per category, per bucket and the pooled Mean, is built the same way:
// accumulate (each frame adds to the OpeCounts of its row and category) -> combine (sums) ->
// finalize (curves, AUCs), see ope_metrics.hpp.
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "eval/breakdowns.hpp"
#include "eval/drift.hpp"
#include "eval/ground_truth.hpp"
#include "eval/ope_metrics.hpp"
#include "eval/overlap.hpp"
#include "src/contracts/eval_settings.hpp"
#include "src/contracts/records.hpp"
#include "src/core/error.hpp"

namespace sot::eval {

// The engine's input is the tracker records of src/contracts.
using contracts::RunKey;
using contracts::TrackRecord;
using contracts::TrackRecordSet;
using contracts::VarSet;

struct EvalConfig {
  OverlapMode overlap_mode = OverlapMode::reference;
  ErrorMode error_mode = ErrorMode::center3d;
  /// The tables' breakdowns (src/contracts/eval_settings.hpp: defaults and checks).
  contracts::Breakdowns breakdowns;
  /// Count every missing frame as overlap 0 / error infinity instead of failing (eval --allow-missing).
  bool allow_missing = false;
  /// The tracklet x runs that failed (run label "tracker [variant]", tracklet token): only their
  /// frames may be missing, counted as overlap 0 / error infinity; any other missing frame is an
  /// error, however many tracklets failed (`sotbench run` passes its failures.json).
  std::set<std::pair<std::string, std::string>> failed;
  /// Add the floor rows (eval/floors.hpp: first box kept, constant-velocity oracle) after the runs.
  bool floors = false;
  int threads = 0;  ///< threads that score frames; 0 = all (results do not depend on it)
  /// Frames per parallel task (>= 1). Tests lower it so that a small input still runs in parallel.
  std::size_t grain = 4096;
};

/// One tracker/variant as it was found in the predictions.
struct RunSummary {
  RunKey key;
  std::vector<std::string> files;
  std::vector<bool> covered;      ///< per category: the run predicted it (else its cells are "-")
  long records = 0;               ///< prediction records used
  long first_frame_records = 0;   ///< of which first frames (scored 1 / 0 by the protocol anyway)
  long missing_frames = 0;        ///< counted as overlap 0 / error infinity (allow_missing, or failed)
  long cue_point_frames = 0;      ///< records giving num_points_with_cues
  std::optional<VarSet> vars;     ///< the run's variables when every record has the same ones
  bool floor = false;             ///< a floor row made from the ground truth (eval/floors.hpp), not a tracker
};

struct ResultRow {
  std::string label;               ///< "MVCTrack [cues-on]", "< 30 m", "cues = on", ...
  int run = -1;                    ///< index into EvalResult::runs; -1 for rows pooled over runs
  std::string bucket;              ///< bucket label ("" for the main table)
  std::string note;                ///< e.g. the runs pooled into a variable's row
  bool floor = false;              ///< the row of a floor run (shown apart, never marked best)
  std::vector<OpeCounts> cells;    ///< per category
  std::vector<bool> covered;       ///< per category

  /// The pooled Mean (combine over every category).
  OpeCounts mean() const;
  /// True when every category is covered (the paper shows "-" for the Mean otherwise).
  bool mean_covered() const;
};

enum class TableKind {
  main,       ///< rows = runs
  breakdown,  ///< rows = runs x buckets of one entry of breakdowns()
  variable,   ///< rows = values of one experiment variable, pooled over the runs having it
  tracklet,   ///< rows = runs x tracklets
};

struct ResultTable {
  std::string id;             ///< main, the breakdown's id (range, density, ...), var:<name>, tracklet
  std::string title;
  std::string bucket_header;  ///< column header of the bucket ("" for the main table)
  std::vector<ResultRow> rows;
  TableKind kind = TableKind::main;
  const Breakdown* breakdown = nullptr;  ///< the entry of a breakdown table
  std::string variable;                  ///< the variable of a variable table
};

struct EvalResult {
  EvalConfig config;
  std::vector<std::string> categories;
  std::vector<long> gt_frames;          ///< per category
  std::vector<int> gt_tracklets;        ///< per category
  std::vector<std::string> protocol_lines;
  std::vector<RunSummary> runs;
  std::vector<ResultTable> tables;      ///< tables[0] is the main table (rows = runs)
  ResultTable tracklets;                ///< one row per run and tracklet (bucket = tracklet token)
  std::vector<std::string> tracklet_scene;   ///< per tracklet row: scene name
  std::vector<double> tracklet_range;        ///< per tracklet row: initial range [m]
  std::vector<std::string> notes;       ///< things the report must say (missing frames, ...)
  DriftReport drift;                    ///< error by frame index, static / moving (eval/drift.hpp)
};

/// The InputError of frames missing from a run with no recorded failure to excuse them. The
/// caller that offers to count them as overlap 0 (eval's --allow-missing, Python's allow_missing)
/// adds how (src/app/scoring.cpp): the engine names no option.
class MissingFramesError : public InputError {
 public:
  using InputError::InputError;
};

/// Scores the predictions against the ground truth. Throws InputError naming the file and line
/// for an unknown tracklet or sample, a duplicate frame, a degenerate box; naming the run, the
/// tracklet and the frame for a missing frame (unless allow_missing; MissingFramesError when no
/// failure excuses it); naming the file for a run whose name is a floor row's (config.floors); and
/// "variables.NAME" for a breakdown variable no record has.
EvalResult evaluate(const GroundTruthIndex& gt, const std::vector<TrackRecordSet>& predictions, const EvalConfig& config);

}  // namespace sot::eval

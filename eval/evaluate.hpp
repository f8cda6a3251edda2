#pragma once
// The OPE evaluation engine: matches prediction records to ground-truth frames, scores every
// frame (overlap, error), and accumulates the frames into the tables of a report. Every table,
// per tracklet, per category, per bucket and the pooled Mean, is built the same way:
// accumulate (each frame adds to the OpeCounts of its row and category) -> combine (sums) ->
// finalize (curves, AUCs), see ope_metrics.hpp.
#include <optional>
#include <string>
#include <vector>

#include "eval/ground_truth.hpp"
#include "eval/ope_metrics.hpp"
#include "eval/overlap.hpp"
#include "eval/predictions.hpp"

namespace sot::eval {

struct EvalConfig {
  OverlapMode overlap_mode = OverlapMode::reference;
  ErrorMode error_mode = ErrorMode::center3d;
  /// Initial-range buckets [m] (range of the tracklet's first box from the ego vehicle):
  /// < e1, [e1, e2), ..., >= ek. Paper Table IV: {30}.
  std::vector<double> range_edges{30.0};
  /// Point-density buckets of the frame's GT box [points]: < e1, e1..e2 (both inclusive),
  /// then (e2, e3], ..., > ek. Paper Fig. 1: {50, 300} -> < 50, 50-300, > 300.
  std::vector<int> density_edges{50, 300};
  /// Experiment variables to break down by; empty = every variable present in the predictions.
  std::vector<std::string> var_breakdowns;
  /// Count a missing frame as overlap 0 / error infinity instead of failing.
  bool allow_missing = false;
  int threads = 0;  ///< threads that score frames; 0 = all (results do not depend on it)
};

/// One tracker/variant as it was found in the predictions.
struct RunSummary {
  RunKey key;
  std::vector<std::string> files;
  std::vector<bool> covered;      ///< per category: the run predicted it (else its cells are "-")
  long records = 0;               ///< prediction records used
  long first_frame_records = 0;   ///< of which first frames (scored 1 / 0 by the protocol anyway)
  long missing_frames = 0;        ///< counted as overlap 0 / error infinity (allow_missing)
  long cue_point_frames = 0;      ///< records giving num_points_with_cues
  std::optional<VarSet> vars;     ///< the run's variables when every record has the same ones
};

struct ResultRow {
  std::string label;               ///< "MVCTrack [cues-on]", "< 30 m", "cues = on", ...
  int run = -1;                    ///< index into EvalResult::runs; -1 for rows pooled over runs
  std::string bucket;              ///< bucket label ("" for the main table)
  std::string note;                ///< e.g. the runs pooled into a variable's row
  std::vector<OpeCounts> cells;    ///< per category
  std::vector<bool> covered;       ///< per category

  /// The pooled Mean (combine over every category).
  OpeCounts mean() const;
  /// True when every category is covered (the paper shows "-" for the Mean otherwise).
  bool mean_covered() const;
};

struct ResultTable {
  std::string id;             ///< main, range, density, density_cues, var:<name>, tracklet
  std::string title;
  std::string bucket_header;  ///< column header of the bucket ("" for the main table)
  std::vector<ResultRow> rows;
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
};

/// Scores the predictions against the ground truth. Throws InputError naming the file and line
/// for an unknown tracklet or sample, a duplicate frame, a degenerate box; naming the run, the
/// tracklet and the frame for a missing frame (unless allow_missing).
EvalResult evaluate(const GroundTruthIndex& gt, const std::vector<PredictionSet>& predictions, const EvalConfig& config);

/// Bucket labels and rules, exposed for tests and reports.
std::vector<std::string> range_bucket_labels(const std::vector<double>& edges);
int range_bucket(double range, const std::vector<double>& edges);
std::vector<std::string> density_bucket_labels(const std::vector<int>& edges);
int density_bucket(int points, const std::vector<int>& edges);

}  // namespace sot::eval

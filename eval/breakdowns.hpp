#pragma once
// The bucketed breakdowns of a report, as one list walked by one loop in evaluate(): each entry
// says its id, title, bucket labels (from the config) and the bucket of a frame. A new breakdown
// is one entry (one bucket function). The rows of each table are the runs x the buckets.
// Tables of other shapes (the main table, the experiment variables pooled over runs, per tracklet)
// are built by evaluate() itself; every table says its kind (ResultTable::kind).
#include <string>
#include <vector>

#include "eval/ground_truth.hpp"
#include "src/contracts/records.hpp"

namespace sot::eval {

struct EvalConfig;
struct RunSummary;

/// What a bucket function sees of one scored frame of one run.
struct FrameContext {
  const GtTracklet& tracklet;
  const GtFrame& gt;
  const contracts::TrackRecord* record;  ///< nullptr for a first frame without a record or a missing frame
  bool static_tracklet;                  ///< is_static_tracklet(tracklet, config.breakdowns.static_threshold_m)
};

/// Which of the paper's tables a breakdown is compared with under `--paper`.
enum class PaperTable { none, by_initial_range };

struct Breakdown {
  const char* id;             ///< stable id in results.csv / results.json
  const char* title;
  const char* bucket_header;  ///< column header of the bucket
  /// Bucket labels for the config; empty = the breakdown is switched off.
  std::vector<std::string> (*labels)(const EvalConfig& config);
  /// Bucket index of a frame, or -1 when the frame does not count in this breakdown.
  int (*bucket)(const FrameContext& frame, const EvalConfig& config);
  /// Whether a run gets rows (nullptr = every run); the table is left out when no run does.
  bool (*has_rows)(const RunSummary& run) = nullptr;
  PaperTable paper = PaperTable::none;
};

/// The breakdowns in report order: initial range (paper Table IV), GT-box point density (paper
/// Fig. 1 bins), GT-box points with virtual cues (runs whose records give num_points_with_cues),
/// the tracklet's motion (static / moving, eval/drift.hpp).
const std::vector<Breakdown>& breakdowns();

/// Bucket labels and rules, exposed for tests and reports.
std::vector<std::string> range_bucket_labels(const std::vector<double>& edges);
int range_bucket(double range, const std::vector<double>& edges);
std::vector<std::string> density_bucket_labels(const std::vector<int>& edges);
int density_bucket(int points, const std::vector<int>& edges);
std::vector<std::string> motion_bucket_labels(double threshold_m);

}  // namespace sot::eval

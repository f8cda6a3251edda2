#pragma once
// How hard a set of tracklets is per category: the floor rows of every report (eval/floors.hpp:
// the first box kept, and the constant-velocity oracle of GT boxes 0 and 1) scored by the OPE
// engine, and the motion the ground truth shows. static_floor / constant_velocity_floor are those
// two rows, so a generation report and a run's report.md give the same floors.
// Motion figures over every step between consecutive frames (dt from the sample timestamps):
// the share of steps faster than 0.5 m/s (horizontal centre speed), speed quantiles [m/s] and
// turn-rate quantiles [deg/s] (|heading change| / dt). They are measured on the boxes as written,
// so annotation jitter is in them.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/contracts/dataset.hpp"
#include "eval/ope_metrics.hpp"

namespace sot::eval {

struct CategoryDifficulty {
  std::string category;
  int tracklets = 0;
  long frames = 0;
  OpeScores static_floor, constant_velocity_floor;  ///< Success / Precision of the two trivial trackers
  long steps = 0;                                   ///< frame-to-frame steps
  double moving_share = 0.0;                        ///< steps faster than 0.5 m/s
  double speed_q50 = 0.0, speed_q90 = 0.0;          ///< [m/s]
  double turn_rate_q50 = 0.0, turn_rate_q90 = 0.0;  ///< [deg/s]
};

struct DatasetDifficulty {
  std::vector<CategoryDifficulty> categories;  ///< in the tracklet set's category order; categories without tracklets left out

  nlohmann::json to_json() const;
  /// A Markdown table, one row per category.
  std::string to_text() const;
};

/// Scores the two floors with evaluate() and measures the motion. threads: as EvalConfig::threads.
DatasetDifficulty measure_difficulty(const contracts::TrackletSet& set, int threads = 0);

}  // namespace sot::eval

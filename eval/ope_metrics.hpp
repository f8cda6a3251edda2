#pragma once
// OPE Success and Precision (PROTOCOL section 3), in TrackEval's shape:
//   accumulate: each frame adds one to a histogram of "how many thresholds it passes"
//               (integer counts, summable over frames, tracklets, categories, buckets),
//   combine:    OpeCounts += OpeCounts (order-free, so 1 or N threads give the same numbers),
//   finalize:   curves and areas under them.
// Success:   21 overlap thresholds numpy.linspace(0, 1, 21), a frame passes t when overlap >= t;
//            AUC by the trapezoid rule x 100.
// Precision: 21 error thresholds numpy.linspace(0, 2, 21) [m], a frame passes d when error <= d;
//            AUC by the trapezoid rule x 100 / 2.
// The first frame of a tracklet is counted (the protocol gives it overlap 1, error 0).
#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace sot::eval {

inline constexpr int kNumThresholds = 21;
using Curve = std::array<double, kNumThresholds>;

/// The thresholds as numpy.linspace(0, max, 21) computes them: i * (max / 20), the last one = max.
const Curve& overlap_thresholds();  ///< 0, 0.05, ..., 1
const Curve& error_thresholds();    ///< 0, 0.1, ..., 2 [m]
/// One line listing both threshold sets (for report headers).
std::string describe_thresholds();

/// Number of overlap thresholds a frame passes (overlap >= t): 0..21. NaN passes none.
int overlap_level(double overlap);
/// Number of error thresholds a frame passes (error <= d): 0..21. Infinity passes none.
int error_level(double error);

/// Summable per-group counts.
struct OpeCounts {
  std::int64_t frames = 0;
  /// overlap_hist[k] = frames passing exactly k overlap thresholds (the first k), k = 0..21.
  std::array<std::int64_t, kNumThresholds + 1> overlap_hist{};
  /// error_hist[k] = frames passing exactly k error thresholds (the largest k), k = 0..21.
  std::array<std::int64_t, kNumThresholds + 1> error_hist{};

  void add_levels(int overlap_level, int error_level) {
    ++frames;
    ++overlap_hist[overlap_level];
    ++error_hist[error_level];
  }
  void add(double overlap, double error) { add_levels(overlap_level(overlap), error_level(error)); }
  OpeCounts& operator+=(const OpeCounts& o);
  friend OpeCounts operator+(OpeCounts a, const OpeCounts& b) { return a += b; }
  friend bool operator==(const OpeCounts&, const OpeCounts&) = default;
};

struct OpeScores {
  std::int64_t frames = 0;
  Curve success_curve{};    ///< fraction of frames with overlap >= t_i
  Curve precision_curve{};  ///< fraction of frames with error <= d_i
  double success = 0;       ///< AUC x 100
  double precision = 0;     ///< AUC x 100 / 2
};

/// Area under y(x) by the trapezoid rule (numpy.trapz(y, x)).
double trapezoid(const Curve& y, const Curve& x);

/// Curves and AUCs; nullopt when there are no frames.
std::optional<OpeScores> finalize(const OpeCounts& counts);

}  // namespace sot::eval

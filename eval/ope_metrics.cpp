#include "eval/ope_metrics.hpp"

#include <cmath>
#include <cstdio>

namespace sot::eval {
namespace {
Curve linspace(double max) {
  Curve c{};
  const double step = max / (kNumThresholds - 1);
  for (int i = 0; i < kNumThresholds; ++i) c[i] = i * step;
  c[kNumThresholds - 1] = max;
  return c;
}
}  // namespace

const Curve& overlap_thresholds() {
  static const Curve c = linspace(1.0);
  return c;
}

const Curve& error_thresholds() {
  static const Curve c = linspace(2.0);
  return c;
}

std::string describe_thresholds() {
  return "success: 21 overlap thresholds 0, 0.05, ..., 1 (overlap >= t), trapezoid AUC x 100; "
         "precision: 21 error thresholds 0, 0.1, ..., 2 m (error <= d), trapezoid AUC x 100 / 2; "
         "every frame counted, the first too; pooled over frames";
}

int overlap_level(double overlap) {
  const Curve& t = overlap_thresholds();
  int k = 0;  // thresholds ascend, so the passed ones are a prefix
  while (k < kNumThresholds && overlap >= t[k]) ++k;
  return k;
}

int error_level(double error) {
  const Curve& d = error_thresholds();
  int k = 0;  // the passed ones are a suffix: count from the largest down
  while (k < kNumThresholds && error <= d[kNumThresholds - 1 - k]) ++k;
  return k;
}

OpeCounts& OpeCounts::operator+=(const OpeCounts& o) {
  frames += o.frames;
  for (int k = 0; k <= kNumThresholds; ++k) {
    overlap_hist[k] += o.overlap_hist[k];
    error_hist[k] += o.error_hist[k];
  }
  return *this;
}

double trapezoid(const Curve& y, const Curve& x) {
  double area = 0.0;
  for (int i = 0; i + 1 < kNumThresholds; ++i) area += (x[i + 1] - x[i]) * (y[i] + y[i + 1]) / 2.0;
  return area;
}

std::optional<OpeScores> finalize(const OpeCounts& counts) {
  if (counts.frames <= 0) return std::nullopt;
  OpeScores s;
  s.frames = counts.frames;
  const double n = static_cast<double>(counts.frames);
  // Frames passing overlap threshold i: those with level > i. Error threshold i (ascending): level
  // >= 21 - i.
  std::int64_t above = 0;
  for (int i = kNumThresholds - 1; i >= 0; --i) {
    above += counts.overlap_hist[i + 1];
    s.success_curve[i] = static_cast<double>(above) / n;
  }
  std::int64_t within = 0;
  for (int i = 0; i < kNumThresholds; ++i) {
    within += counts.error_hist[kNumThresholds - i];
    s.precision_curve[i] = static_cast<double>(within) / n;
  }
  s.success = trapezoid(s.success_curve, overlap_thresholds()) * 100.0 / overlap_thresholds().back();
  s.precision = trapezoid(s.precision_curve, error_thresholds()) * 100.0 / error_thresholds().back();
  return s;
}

}  // namespace sot::eval

#include "eval/difficulty.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "eval/evaluate.hpp"
#include "eval/floors.hpp"
#include "eval/tracklet_adapter.hpp"

namespace sot::eval {
namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size()) - 1.0, std::floor(q * static_cast<double>(v.size()))));
  return v[i];
}

}  // namespace

DatasetDifficulty measure_difficulty(const contracts::TrackletSet& set, int threads) {
  DatasetDifficulty out;
  std::vector<std::string> categories;
  for (const auto& name : set.fingerprint.category_order) {
    const auto it = set.fingerprint.per_category.find(name);
    if (it != set.fingerprint.per_category.end() && it->second.tracklets > 0) categories.push_back(name);
  }
  if (categories.empty()) return out;
  const GroundTruth gt = ground_truth_from(set, categories, {});
  const GroundTruthIndex index(gt);
  EvalConfig config;
  config.threads = threads;
  // The report's floor rows (eval/floors.hpp), so the generation report and report.md agree.
  const EvalResult result = evaluate(index, {floor_predictions(gt)}, config);
  const ResultTable& main = result.tables.front();
  for (std::size_t c = 0; c < categories.size(); ++c) {
    CategoryDifficulty d;
    d.category = categories[c];
    d.frames = result.gt_frames[c];
    d.tracklets = result.gt_tracklets[c];
    for (const ResultRow& row : main.rows) {
      const auto s = finalize(row.cells[c]);
      if (!s) continue;
      (floors()[static_cast<std::size_t>(row.run)].kind == FloorKind::first_box ? d.static_floor : d.constant_velocity_floor) = *s;
    }
    std::vector<double> speeds, turn_rates;
    for (const contracts::Tracklet& t : set.tracklets) {
      if (t.category != d.category) continue;
      for (std::size_t k = 1; k < t.frames.size(); ++k) {
        const double dt = static_cast<double>(t.frames[k].timestamp - t.frames[k - 1].timestamp) * 1e-6;
        if (dt <= 0.0) continue;
        const Box& a = t.frames[k - 1].gt_box;
        const Box& b = t.frames[k].gt_box;
        speeds.push_back((b.center - a.center).head<2>().norm() / dt);
        turn_rates.push_back(std::abs(wrap_angle(b.yaw() - a.yaw())) * 180.0 / M_PI / dt);
      }
    }
    d.steps = static_cast<long>(speeds.size());
    d.moving_share = speeds.empty() ? 0.0
                                    : static_cast<double>(std::count_if(speeds.begin(), speeds.end(), [](double v) { return v > 0.5; })) /
                                          static_cast<double>(speeds.size());
    d.speed_q50 = quantile(speeds, 0.5), d.speed_q90 = quantile(speeds, 0.9);
    d.turn_rate_q50 = quantile(turn_rates, 0.5), d.turn_rate_q90 = quantile(turn_rates, 0.9);
    out.categories.push_back(d);
  }
  return out;
}

nlohmann::json DatasetDifficulty::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& d : categories) {
    j[d.category] = {{"tracklets", d.tracklets},
                     {"frames", d.frames},
                     {"static_floor", {{"success", d.static_floor.success}, {"precision", d.static_floor.precision}}},
                     {"constant_velocity_floor", {{"success", d.constant_velocity_floor.success}, {"precision", d.constant_velocity_floor.precision}}},
                     {"steps", d.steps},
                     {"moving_share", d.moving_share},
                     {"speed_mps", {{"q50", d.speed_q50}, {"q90", d.speed_q90}}},
                     {"turn_rate_dps", {{"q50", d.turn_rate_q50}, {"q90", d.turn_rate_q90}}}};
  }
  return j;
}

std::string DatasetDifficulty::to_text() const {
  std::ostringstream o;
  o << "| category | tracklets / frames | static floor (Success / Precision) | constant-velocity floor | steps > 0.5 m/s | speed q50 / q90 [m/s] | turn rate q50 / q90 [deg/s] |\n";
  o << "|---|---|---|---|---|---|---|\n";
  char line[512];
  for (const auto& d : categories) {
    std::snprintf(line, sizeof line, "| %s | %d / %ld | %.1f / %.1f | %.1f / %.1f | %.1f%% | %.2f / %.2f | %.1f / %.1f |\n", d.category.c_str(),
                  d.tracklets, d.frames, d.static_floor.success, d.static_floor.precision, d.constant_velocity_floor.success,
                  d.constant_velocity_floor.precision, 100.0 * d.moving_share, d.speed_q50, d.speed_q90, d.turn_rate_q50, d.turn_rate_q90);
    o << line;
  }
  return o.str();
}

}  // namespace sot::eval

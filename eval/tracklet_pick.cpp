#include "eval/tracklet_pick.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace sot::eval {

double pick_difference(const PickCandidate& c) {
  if (c.success.empty()) return 0.0;
  const double d = c.success.size() == 1 ? 100.0 - c.success[0] : std::abs(c.success[0] - c.success[1]);
  return std::isfinite(d) ? d : 0.0;  // a run without a score on it (NaN) does not differ
}

std::vector<std::size_t> pick_tracklets(const std::vector<PickCandidate>& candidates, std::size_t n) {
  struct Key {
    int tier;
    double difference;
    const std::string* token;
  };
  std::vector<Key> keys;
  for (const PickCandidate& c : candidates) {
    const double d = pick_difference(c);
    const bool differ = d >= kDifferentSuccess;
    keys.push_back({differ && c.mean_gt_points < kSparseMeanPoints ? 0 : differ ? 1 : 2, d, &c.token});
  }
  std::vector<std::size_t> order(candidates.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const Key& x = keys[a];
    const Key& y = keys[b];
    return std::tie(x.tier, y.difference, *x.token) < std::tie(y.tier, x.difference, *y.token);
  });
  if (order.size() > n) order.resize(n);
  return order;
}

std::vector<int> spread_frames(int frames, int k) {
  std::vector<int> out;
  if (frames <= 0 || k <= 0) return out;
  if (frames <= k) {
    for (int i = 0; i < frames; ++i) out.push_back(i);
    return out;
  }
  if (k == 1) return {frames - 1};
  for (int i = 0; i < k; ++i) {
    const long num = static_cast<long>(i) * (frames - 1);
    const int f = static_cast<int>((2 * num + (k - 1)) / (2L * (k - 1)));  // round half up
    if (out.empty() || out.back() != f) out.push_back(f);
  }
  return out;
}

}  // namespace sot::eval

#include "datasets/synth/record_targets.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>
#include <stdexcept>
#include <unordered_map>

#include "datasets/synth/random.hpp"
#include "src/core/error.hpp"

namespace sot::synth {
namespace {

// One scene's instances as annotation chains: chain[i] = indices into sample_annotation, in
// prev -> next order, of instance i.
std::vector<std::vector<std::size_t>> annotation_chains(const nuscenes::Tables& T) {
  std::unordered_map<Token, std::size_t, TokenHash> index;
  index.reserve(T.sample_annotation.size());
  for (std::size_t i = 0; i < T.sample_annotation.size(); ++i) index.emplace(T.sample_annotation[i].token, i);
  std::vector<std::vector<std::size_t>> chains(T.instance.size());
  std::size_t linked = 0;
  for (std::size_t i = 0; i < T.instance.size(); ++i) {
    const nuscenes::Instance& inst = T.instance[i];
    for (Token t = inst.first_annotation_token; !t.is_null();) {
      const auto it = index.find(t);
      if (it == index.end() || chains[i].size() >= T.sample_annotation.size())
        throw std::invalid_argument("reduce_to_targets: broken annotation chain of instance " + inst.token.str());
      chains[i].push_back(it->second);
      t = T.sample_annotation[it->second].next;
    }
    if (chains[i].empty() || static_cast<int>(chains[i].size()) != inst.nbr_annotations ||
        T.sample_annotation[chains[i].back()].token != inst.last_annotation_token)
      throw std::invalid_argument("reduce_to_targets: instance " + inst.token.str() + " does not match its annotation chain");
    linked += chains[i].size();
  }
  if (linked != T.sample_annotation.size())
    throw std::invalid_argument("reduce_to_targets: annotations outside every instance's chain");
  return chains;
}

// The order in which a scene's instances are dropped: ascending u * sqrt(length) with u uniform
// from the seed, so short-lived instances tend to go first and the kept ones hold enough
// annotations for the annotation target (ties by index).
std::vector<std::size_t> drop_order(const std::vector<std::vector<std::size_t>>& chains, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<std::pair<double, std::size_t>> keys(chains.size());
  for (std::size_t i = 0; i < chains.size(); ++i) keys[i] = {rng.uniform() * std::sqrt(static_cast<double>(chains[i].size())), i};
  std::sort(keys.begin(), keys.end());
  std::vector<std::size_t> order(chains.size());
  for (std::size_t i = 0; i < keys.size(); ++i) order[i] = keys[i].second;
  return order;
}

struct SceneCandidates {
  std::vector<std::vector<std::size_t>> chains;
  std::vector<std::size_t> order;  // drop order
};

// Keeps instances keep[i] with annotations chains[i][begin[i] .. end[i]) and rewrites the links.
void rebuild(nuscenes::Tables& T, const SceneCandidates& c, const std::vector<char>& keep, const std::vector<std::size_t>& begin,
             const std::vector<std::size_t>& end) {
  std::vector<char> kept_annotation(T.sample_annotation.size(), 0);
  std::vector<nuscenes::Instance> instances;
  for (std::size_t i = 0; i < T.instance.size(); ++i) {
    if (!keep[i]) continue;
    const auto& chain = c.chains[i];
    for (std::size_t k = begin[i]; k < end[i]; ++k) kept_annotation[chain[k]] = 1;
    T.sample_annotation[chain[begin[i]]].prev = Token::null();
    T.sample_annotation[chain[end[i] - 1]].next = Token::null();
    nuscenes::Instance inst = T.instance[i];
    inst.nbr_annotations = static_cast<int>(end[i] - begin[i]);
    inst.first_annotation_token = T.sample_annotation[chain[begin[i]]].token;
    inst.last_annotation_token = T.sample_annotation[chain[end[i] - 1]].token;
    instances.push_back(inst);
  }
  std::vector<nuscenes::SampleAnnotation> annotations;
  annotations.reserve(static_cast<std::size_t>(std::count(kept_annotation.begin(), kept_annotation.end(), 1)));
  for (std::size_t a = 0; a < T.sample_annotation.size(); ++a)
    if (kept_annotation[a]) annotations.push_back(std::move(T.sample_annotation[a]));
  T.instance = std::move(instances);
  T.sample_annotation = std::move(annotations);
}

}  // namespace

std::vector<long> spread_evenly(const std::vector<long>& lo, const std::vector<long>& hi, long total) {
  if (lo.size() != hi.size()) throw std::invalid_argument("spread_evenly: lo and hi differ in size");
  long sum_lo = 0, sum_hi = 0, max_hi = 0;
  for (std::size_t i = 0; i < lo.size(); ++i) {
    if (lo[i] > hi[i]) throw std::invalid_argument("spread_evenly: lo > hi");
    sum_lo += lo[i], sum_hi += hi[i], max_hi = std::max(max_hi, hi[i]);
  }
  if (total < sum_lo || total > sum_hi) throw std::invalid_argument("spread_evenly: total outside [sum lo, sum hi]");
  auto filled = [&](long level) {
    long s = 0;
    for (std::size_t i = 0; i < lo.size(); ++i) s += std::clamp(level, lo[i], hi[i]);
    return s;
  };
  long a = 0, b = max_hi;  // filled(a) <= total; find the largest such level
  while (a < b) {
    const long m = a + (b - a + 1) / 2;
    if (filled(m) <= total) a = m;
    else b = m - 1;
  }
  std::vector<long> t(lo.size());
  long left = total;
  for (std::size_t i = 0; i < lo.size(); ++i) left -= (t[i] = std::clamp(a, lo[i], hi[i]));
  for (std::size_t i = 0; i < lo.size() && left > 0; ++i)
    if (t[i] < hi[i] && lo[i] <= a) ++t[i], --left;
  return t;
}

ReductionSummary reduce_to_targets(std::vector<SceneResult>& scenes, long instances, long annotations, std::uint64_t seed) {
  const std::size_t n = scenes.size();
  ReductionSummary summary;
  std::vector<SceneCandidates> cand(n);
  std::vector<long> zero(n, 0), num_inst(n), num_ann(n);
  for (std::size_t s = 0; s < n; ++s) {
    const nuscenes::Tables& T = scenes[s].tables;
    cand[s].chains = annotation_chains(T);
    cand[s].order = drop_order(cand[s].chains, derive_seed(derive_seed(seed, {s}), {4}));
    num_inst[s] = static_cast<long>(T.instance.size());
    num_ann[s] = static_cast<long>(T.sample_annotation.size());
    summary.candidate_instances += num_inst[s];
    summary.candidate_annotations += num_ann[s];
  }

  // Instances per scene, then which ones are kept: all but the first ones of the drop order.
  if (instances > 0 && instances > summary.candidate_instances)
    throw InputError("", "output.target_instances",
                     std::to_string(instances) + " instances asked but the " + std::to_string(n) + " scenes have only " +
                         std::to_string(summary.candidate_instances) + " candidates (raise the world's agent densities)");
  summary.scene_instances = instances > 0 ? spread_evenly(zero, num_inst, instances) : num_inst;
  std::vector<std::vector<char>> keep(n);
  std::vector<long> kept_ann(n, 0);
  for (std::size_t s = 0; s < n; ++s) {
    keep[s].assign(static_cast<std::size_t>(num_inst[s]), 1);
    const long drop = num_inst[s] - summary.scene_instances[s];
    for (long d = 0; d < drop; ++d) keep[s][cand[s].order[static_cast<std::size_t>(d)]] = 0;
    for (std::size_t i = 0; i < keep[s].size(); ++i)
      if (keep[s][i]) kept_ann[s] += static_cast<long>(cand[s].chains[i].size());
  }

  // Annotations per scene: at least one per kept instance, at most all of theirs.
  long kept_total = 0;
  for (long k : kept_ann) kept_total += k;
  if (annotations > 0 && annotations > kept_total)
    throw InputError("", "output.target_annotations",
                     std::to_string(annotations) + " annotations asked but the " + std::to_string(summary.scene_instances.size()) +
                         " scenes' kept instances have only " + std::to_string(kept_total) +
                         " candidates (raise the world's agent densities or annotation range)");
  if (annotations > 0 && annotations < (instances > 0 ? instances : summary.candidate_instances))
    throw InputError("", "output.target_annotations", "fewer annotations than instances asked");
  summary.scene_annotations = annotations > 0 ? spread_evenly(summary.scene_instances, kept_ann, annotations) : kept_ann;

  // Trim: each step removes the first or last annotation of an instance drawn with weight =
  // its annotations beyond the first (so every kept instance keeps at least one).
  for (std::size_t s = 0; s < n; ++s) {
    const std::size_t m = keep[s].size();
    std::vector<std::size_t> begin(m, 0), end(m);
    std::vector<long> spare(m, 0);
    for (std::size_t i = 0; i < m; ++i) {
      end[i] = cand[s].chains[i].size();
      if (keep[s][i]) spare[i] = static_cast<long>(end[i]) - 1;
    }
    long spare_total = std::accumulate(spare.begin(), spare.end(), 0L);
    Rng rng(derive_seed(derive_seed(seed, {s}), {5}));
    for (long r = kept_ann[s] - summary.scene_annotations[s]; r > 0; --r) {
      long u = static_cast<long>(rng.uniform() * static_cast<double>(spare_total));
      std::size_t i = 0;
      while (i + 1 < m && (spare[i] == 0 || u >= spare[i])) u -= spare[i], ++i;
      if (rng.chance(0.5)) ++begin[i];
      else --end[i];
      --spare[i], --spare_total;
    }
    rebuild(scenes[s].tables, cand[s], keep[s], begin, end);
    summary.instances += static_cast<long>(scenes[s].tables.instance.size());
    summary.annotations += static_cast<long>(scenes[s].tables.sample_annotation.size());
  }
  return summary;
}

}  // namespace sot::synth

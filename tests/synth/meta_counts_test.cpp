// Exact instance / annotation counts of table-only presets (the mechanism trainval-meta uses for
// the real 64,386 / 1,166,187): the even spread of per-scene targets (hand-computed cases and a
// brute-force oracle), the reduction on hand-built chains, and a small generated preset whose
// tables hit the targets exactly, with consistent chains, as contiguous sub-runs of the untrimmed
// dataset's chains, identical on 1 and 2 threads.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <unordered_map>

#include <unistd.h>

#include "datasets/nuscenes/dataset.hpp"
#include "datasets/synth/config.hpp"
#include "datasets/synth/generator.hpp"
#include "datasets/synth/random.hpp"
#include "datasets/synth/record_targets.hpp"
#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "tests/support/scratch_dir.hpp"

namespace fs = std::filesystem;
using sot::Token;
using sot::synth::SceneResult;

namespace {

// --- spread_evenly -----------------------------------------------------------------------------

TEST(SpreadEvenly, HandComputedCases) {
  using sot::synth::spread_evenly;
  // Level 4 fills 4 + 1 + 4 = 9 exactly.
  EXPECT_EQ(spread_evenly({0, 0, 0}, {5, 1, 10}, 9), (std::vector<long>{4, 1, 4}));
  // Level 4 fills 9, level 5 would fill 11: the one left goes to the first scene with room.
  EXPECT_EQ(spread_evenly({0, 0, 0}, {5, 1, 10}, 10), (std::vector<long>{5, 1, 4}));
  EXPECT_EQ(spread_evenly({0, 0, 0}, {5, 1, 10}, 16), (std::vector<long>{5, 1, 10}));
  EXPECT_EQ(spread_evenly({0, 0, 0}, {5, 1, 10}, 0), (std::vector<long>{0, 0, 0}));
  // Lower bounds: the first scene must keep 7; level 3 fills 7 + 3 + 3 = 13.
  EXPECT_EQ(spread_evenly({7, 0, 2}, {9, 9, 9}, 13), (std::vector<long>{7, 3, 3}));
  EXPECT_EQ(spread_evenly({7, 0, 2}, {9, 9, 9}, 14), (std::vector<long>{7, 4, 3}));
  EXPECT_THROW(spread_evenly({0, 0}, {3, 3}, 7), std::invalid_argument);
  EXPECT_THROW(spread_evenly({2, 2}, {3, 3}, 3), std::invalid_argument);
}

// Random bounds: sum and bounds hold, no unit can move from a larger to a smaller scene, and the
// sum of squares equals the minimum over every vector within the bounds (brute force).
TEST(SpreadEvenly, SumBoundsAndEvennessOnRandomCases) {
  sot::synth::Rng rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = rng.integer(1, 5);
    std::vector<long> lo(n), hi(n);
    long sum_lo = 0, sum_hi = 0;
    for (int i = 0; i < n; ++i) {
      lo[i] = rng.integer(0, 4);
      hi[i] = lo[i] + rng.integer(0, 6);
      sum_lo += lo[i], sum_hi += hi[i];
    }
    const long total = rng.integer(static_cast<int>(sum_lo), static_cast<int>(sum_hi));
    const auto t = sot::synth::spread_evenly(lo, hi, total);
    long sum = 0;
    for (int i = 0; i < n; ++i) {
      EXPECT_GE(t[i], lo[i]);
      EXPECT_LE(t[i], hi[i]);
      sum += t[i];
    }
    EXPECT_EQ(sum, total);
    // Even: moving one unit from j to i (i smaller by 2 or more) is never possible within bounds.
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (t[i] + 2 <= t[j]) {
          EXPECT_TRUE(t[i] == hi[i] || t[j] == lo[j]) << "trial " << trial;
        }
    // The same as the best of all vectors by the sum of squares (brute force).
    long best = -1;
    std::vector<long> v(lo);
    while (true) {
      long s = 0, sq = 0;
      for (int i = 0; i < n; ++i) s += v[i], sq += v[i] * v[i];
      if (s == total && (best < 0 || sq < best)) best = sq;
      int k = 0;
      while (k < n && v[k] == hi[k]) v[k] = lo[k], ++k;
      if (k == n) break;
      ++v[k];
    }
    long sq = 0;
    for (long x : t) sq += x * x;
    EXPECT_EQ(sq, best) << "trial " << trial;
  }
}

// --- reduce_to_targets on hand-built chains ----------------------------------------------------

// A scene with instances of the given annotation counts, chained as the generator writes them.
SceneResult scene_with_runs(int scene, const std::vector<int>& lengths) {
  SceneResult r;
  auto& T = r.tables;
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    sot::nuscenes::Instance inst;
    inst.token = sot::make_token("test/instance", (std::uint64_t(scene) << 32) | i);
    for (int k = 0; k < lengths[i]; ++k) {
      sot::nuscenes::SampleAnnotation a;
      a.token = sot::make_token("test/annotation", (std::uint64_t(scene) << 32) | T.sample_annotation.size());
      a.instance_token = inst.token;
      a.num_lidar_pts = 100 * static_cast<int>(i) + k;  // identifies the frame
      if (k > 0) {
        a.prev = T.sample_annotation.back().token;
        T.sample_annotation.back().next = a.token;
      }
      T.sample_annotation.push_back(a);
    }
    inst.nbr_annotations = lengths[i];
    inst.first_annotation_token = T.sample_annotation[T.sample_annotation.size() - lengths[i]].token;
    inst.last_annotation_token = T.sample_annotation.back().token;
    T.instance.push_back(inst);
  }
  return r;
}

// Checks the links of one scene's tables and returns, per instance token, its chain's frame ids.
std::map<Token, std::vector<int>> checked_chains(const sot::nuscenes::Tables& T) {
  std::unordered_map<Token, const sot::nuscenes::SampleAnnotation*, sot::TokenHash> by_token;
  for (const auto& a : T.sample_annotation) by_token[a.token] = &a;
  std::map<Token, std::vector<int>> chains;
  std::size_t reached = 0;
  for (const auto& inst : T.instance) {
    auto& frames = chains[inst.token];
    Token prev = Token::null(), t = inst.first_annotation_token;
    while (!t.is_null()) {
      const auto* a = by_token.at(t);
      EXPECT_EQ(a->prev, prev);
      EXPECT_EQ(a->instance_token, inst.token);
      frames.push_back(a->num_lidar_pts);
      prev = t, t = a->next;
    }
    EXPECT_EQ(prev, inst.last_annotation_token);
    EXPECT_EQ(static_cast<int>(frames.size()), inst.nbr_annotations);
    EXPECT_GE(inst.nbr_annotations, 1);
    reached += frames.size();
  }
  EXPECT_EQ(reached, T.sample_annotation.size());
  return chains;
}

std::vector<SceneResult> three_scenes() {
  std::vector<SceneResult> s;
  s.push_back(scene_with_runs(0, {5, 1, 3, 8, 2}));   // 5 instances, 19 annotations
  s.push_back(scene_with_runs(1, {2, 2}));            // 2 instances, 4 annotations
  s.push_back(scene_with_runs(2, {10, 4, 6, 1}));     // 4 instances, 21 annotations
  return s;
}

TEST(ReduceToTargets, HitsTheTotalsWithEvenSceneTargetsAndContiguousRuns) {
  auto scenes = three_scenes();
  const auto summary = sot::synth::reduce_to_targets(scenes, 8, 20, 5);
  EXPECT_EQ(summary.candidate_instances, 11);
  EXPECT_EQ(summary.candidate_annotations, 44);
  EXPECT_EQ(summary.instances, 8);
  EXPECT_EQ(summary.annotations, 20);
  // Instances: level 3 fills 3 + 2 + 3 = 8.
  EXPECT_EQ(summary.scene_instances, (std::vector<long>{3, 2, 3}));
  long instances = 0, annotations = 0;
  for (std::size_t s = 0; s < scenes.size(); ++s) {
    const auto& T = scenes[s].tables;
    EXPECT_EQ(static_cast<long>(T.instance.size()), summary.scene_instances[s]);
    EXPECT_EQ(static_cast<long>(T.sample_annotation.size()), summary.scene_annotations[s]);
    instances += static_cast<long>(T.instance.size());
    annotations += static_cast<long>(T.sample_annotation.size());
    // Each kept instance's frames are a contiguous run of its original frames 100 i + 0 .. len - 1.
    for (const auto& [token, frames] : checked_chains(T)) {
      ASSERT_FALSE(frames.empty());
      for (std::size_t k = 1; k < frames.size(); ++k) EXPECT_EQ(frames[k], frames[k - 1] + 1);
      EXPECT_EQ(frames.front() / 100, frames.back() / 100);
    }
  }
  EXPECT_EQ(instances, 8);
  EXPECT_EQ(annotations, 20);
  // Scene 1 keeps both instances and all 4 annotations (its maximum); the other 16 are spread evenly.
  EXPECT_EQ(summary.scene_annotations[1], 4);
  EXPECT_EQ(summary.scene_annotations[0] + summary.scene_annotations[2], 16);
}

TEST(ReduceToTargets, SameSeedSameResultOtherSeedOtherChoice) {
  auto a = three_scenes(), b = three_scenes();
  sot::synth::reduce_to_targets(a, 8, 20, 5);
  sot::synth::reduce_to_targets(b, 8, 20, 5);
  bool differs = false;
  for (std::uint64_t seed = 6; seed < 16 && !differs; ++seed) {
    auto c = three_scenes();
    sot::synth::reduce_to_targets(c, 8, 20, seed);
    for (std::size_t s = 0; s < c.size(); ++s)
      differs = differs || checked_chains(c[s].tables) != checked_chains(a[s].tables);
  }
  for (std::size_t s = 0; s < a.size(); ++s) EXPECT_EQ(checked_chains(a[s].tables), checked_chains(b[s].tables));
  EXPECT_TRUE(differs);
}

TEST(ReduceToTargets, ZeroTargetsKeepEverythingOfThatTable) {
  auto scenes = three_scenes();
  const auto summary = sot::synth::reduce_to_targets(scenes, 0, 30, 1);  // annotations only
  EXPECT_EQ(summary.instances, 11);
  EXPECT_EQ(summary.annotations, 30);
  auto more = three_scenes();
  const auto kept = sot::synth::reduce_to_targets(more, 6, 0, 1);  // instances only: their annotations kept whole
  EXPECT_EQ(kept.instances, 6);
  const auto original = checked_chains(three_scenes()[0].tables);
  for (const auto& [token, frames] : checked_chains(more[0].tables)) EXPECT_EQ(frames, original.at(token));
}

TEST(ReduceToTargets, TooFewCandidatesIsAnErrorSayingSo) {
  auto expect_error = [](long instances, long annotations, const std::string& where, const std::string& problem) {
    auto scenes = three_scenes();
    try {
      sot::synth::reduce_to_targets(scenes, instances, annotations, 0);
      ADD_FAILURE() << "no error for " << instances << " / " << annotations;
    } catch (const sot::InputError& e) {
      EXPECT_EQ(e.where(), where);
      EXPECT_EQ(e.problem(), problem);
    }
  };
  expect_error(12, 20, "output.target_instances",
               "12 instances asked but the 3 scenes have only 11 candidates (raise the world's agent densities)");
  // 3 + 2 + 3 kept instances hold fewer than all 44 annotations.
  auto scenes = three_scenes();
  try {
    sot::synth::reduce_to_targets(scenes, 8, 44, 0);
    ADD_FAILURE() << "no error for 8 / 44";
  } catch (const sot::InputError& e) {
    EXPECT_EQ(e.where(), "output.target_annotations");
    EXPECT_EQ(e.problem().rfind("44 annotations asked but the 3 scenes' kept instances have only ", 0), 0u) << e.problem();
  }
  expect_error(0, 10, "output.target_annotations", "fewer annotations than instances asked");
}

// --- a small generated preset -------------------------------------------------------------------

sot::synth::GeneratorConfig small_tables_preset(long instances, long annotations) {
  const nlohmann::json j = {
      {"preset", "meta-small"},
      {"output", {{"scenes", 3}, {"keyframes_per_scene", 8}, {"scene_names", "trainval"}, {"tables_only", true},
                  {"images", false}, {"masks", false}, {"target_instances", instances}, {"target_annotations", annotations}}}};
  return sot::synth::config_from_json(j, "meta-small.json");
}

std::map<std::string, std::string> table_files(const std::string& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(root + "/v1.0-synth-meta-small")) files[e.path().filename().string()] = sot::read_file(e.path().string());
  return files;
}

TEST(GeneratedTargets, SmallPresetHitsItsTargetsExactlyOnAnyThreadCount) {
  const sot::testing::ScratchDir all_scratch("meta-all"), two_scratch("meta-two"), one_scratch("meta-one");
  const std::string all_dir = all_scratch.str(), two_dir = two_scratch.str(), one_dir = one_scratch.str();
  sot::synth::GenerationOptions options;
  options.seed = 4;
  options.threads = 2;
  options.dataroot = all_dir;
  const auto all = sot::synth::generate_dataset(small_tables_preset(0, 0), options);
  const long cand_inst = static_cast<long>(all.records.instance), cand_ann = static_cast<long>(all.records.sample_annotation);
  ASSERT_GT(cand_inst, 20);
  // Targets well inside the candidates: two thirds of the instances, 60% of the annotations.
  const long want_inst = cand_inst * 2 / 3, want_ann = cand_ann * 6 / 10;
  ASSERT_GT(want_ann, want_inst);

  options.dataroot = two_dir;
  const auto two = sot::synth::generate_dataset(small_tables_preset(want_inst, want_ann), options);
  EXPECT_EQ(static_cast<long>(two.records.instance), want_inst);
  EXPECT_EQ(static_cast<long>(two.records.sample_annotation), want_ann);
  EXPECT_EQ(two.records.sample, all.records.sample);  // other tables untouched
  EXPECT_EQ(two.records.sample_data, all.records.sample_data);
  long per_category = 0;  // the report counts the reduced tables
  for (const auto& [cat, count] : two.annotations.per_category) per_category += count;
  EXPECT_EQ(per_category, want_ann);

  // The reader opens it; chains are consistent and each kept instance's annotations are a
  // contiguous run of the untrimmed dataset's annotations of that instance, records unchanged.
  const auto full = sot::nuscenes::Dataset::open(all_dir, "v1.0-synth-meta-small");
  const auto cut = sot::nuscenes::Dataset::open(two_dir, "v1.0-synth-meta-small");
  EXPECT_EQ(static_cast<long>(cut.tables().instance.size()), want_inst);
  EXPECT_EQ(static_cast<long>(cut.tables().sample_annotation.size()), want_ann);
  checked_chains(full.tables());
  checked_chains(cut.tables());
  std::unordered_map<Token, const sot::nuscenes::SampleAnnotation*, sot::TokenHash> full_ann;
  for (const auto& a : full.tables().sample_annotation) full_ann[a.token] = &a;
  std::map<Token, std::vector<Token>> full_runs;
  for (const auto& inst : full.tables().instance)
    for (Token t = inst.first_annotation_token; !t.is_null(); t = full_ann.at(t)->next) full_runs[inst.token].push_back(t);
  std::map<Token, std::vector<Token>> kept;
  for (const auto& a : cut.tables().sample_annotation) {
    kept[a.instance_token].push_back(a.token);
    const auto* f = full_ann.at(a.token);
    EXPECT_EQ(a.sample_token, f->sample_token);
    EXPECT_EQ(a.translation, f->translation);
    EXPECT_EQ(a.num_lidar_pts, f->num_lidar_pts);
    EXPECT_EQ(a.visibility_token, f->visibility_token);
  }
  for (const auto& inst : cut.tables().instance) {
    ASSERT_TRUE(full_runs.count(inst.token));
    const auto& run = full_runs.at(inst.token);
    const auto& k = kept.at(inst.token);
    EXPECT_NE(std::search(run.begin(), run.end(), k.begin(), k.end()), run.end()) << inst.token.str();
  }

  // Per scene the instance targets are even: a scene has 2+ fewer than another only if it kept all its candidates.
  auto per_scene = [](const sot::nuscenes::Tables& t) {
    std::map<Token, long> n;
    for (const auto& s : t.scene) n[s.token] = 0;
    for (const auto& inst : t.instance) {
      const auto& first = t.sample_annotation[static_cast<std::size_t>(inst.first_annotation_index)];
      ++n[t.sample[static_cast<std::size_t>(first.sample_index)].scene_token];
    }
    return n;
  };
  const auto cand = per_scene(full.tables()), got = per_scene(cut.tables());
  ASSERT_EQ(got.size(), 3u);
  for (const auto& [si, ni] : got)
    for (const auto& [sj, nj] : got)
      if (ni + 2 <= nj) {
        EXPECT_EQ(ni, cand.at(si));
      }

  options.dataroot = one_dir;
  options.threads = 1;
  sot::synth::generate_dataset(small_tables_preset(want_inst, want_ann), options);
  const auto files_two = table_files(two_dir), files_one = table_files(one_dir);
  EXPECT_GE(files_two.size(), 13u);
  EXPECT_TRUE(files_two == files_one);
}

TEST(GeneratedTargets, TargetsNeedTablesOnlyAndEnoughCandidates) {
  nlohmann::json j = {{"preset", "x"}, {"output", {{"target_instances", 10}}}};
  try {
    sot::synth::config_from_json(j, "p.json");
    ADD_FAILURE() << "no error";
  } catch (const sot::InputError& e) {
    EXPECT_EQ(e.where(), "output.target_instances");
    EXPECT_EQ(e.problem(), "needs output.tables_only (data files would show dropped instances)");
  }
  j = {{"preset", "x"}, {"output", {{"tables_only", true}, {"target_instances", 10}, {"target_annotations", 9}}}};
  EXPECT_THROW(sot::synth::config_from_json(j, "p.json"), sot::InputError);
  sot::synth::GenerationOptions options;
  const sot::testing::ScratchDir scratch("meta-short");
  options.dataroot = scratch.str();
  options.threads = 2;
  try {
    sot::synth::generate_dataset(small_tables_preset(100000, 0), options);
    ADD_FAILURE() << "no error";
  } catch (const sot::InputError& e) {
    EXPECT_EQ(e.where(), "output.target_instances");
    EXPECT_EQ(e.problem().rfind("100000 instances asked but the 3 scenes have only ", 0), 0u) << e.problem();
  }
}

}  // namespace

#include "src/runner/run_experiment.hpp"

#include <algorithm>
#include <atomic>
#include <tuple>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <optional>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "src/contracts/records.hpp"
#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/runner/steps.hpp"
#include "src/trackers/registry.hpp"

namespace sot::runner {

namespace {

bool reads_points(const ExperimentConfig& config) {
  if (config.any_points()) return true;
  for (const CueVariant& v : config.variants)
    if (v.cues) return true;
  return false;
}

// The message of an InputError as the CLI prints it (file: where: problem).
std::string describe(const InputError& e) { return e.what(); }

}  // namespace

void write_track_cache_summary(const std::string& dir, const std::string& folder, std::size_t runs, const TrackCacheStats& stats) {
  const nlohmann::ordered_json j = {{"folder", folder},       {"tracklet_runs", runs},         {"hits", stats.hits},
                                    {"stored", stats.stored}, {"rejected", stats.rejected}, {"uncacheable", stats.uncacheable},
                                    {"store_failures", stats.store_failures}};
  write_file_atomically((std::filesystem::path(dir) / "track_cache.json").string(), j.dump(1) + "\n");
}

namespace {

// The records of one tracker run x variant over a tracklet, from computed or cached frames.
void append_records(std::string& text, const contracts::Tracklet& tracklet, const contracts::RunKey& key, const contracts::VarSet& vars,
                    const std::vector<CachedFrame>& frames) {
  for (std::size_t k = 0; k < frames.size(); ++k) {
    contracts::TrackRecordOut r;
    r.run = key;
    r.vars = vars;
    r.tracklet = tracklet.instance_token;
    r.sample = tracklet.frames[k].sample_token;
    r.box = frames[k].box;
    r.num_points_with_cues = frames[k].num_points_with_cues;
    text += contracts::format_record_jsonl(r);
    text += '\n';
  }
}

// The entry keys of every tracker x variant of a tracklet (tracker-major; nothing: not cached).
std::vector<std::optional<Hash128>> entry_keys(const contracts::Dataset& dataset, const contracts::Tracklet& tracklet,
                                                     const ExperimentConfig& config, TrackletCaches& caches, bool points) {
  std::vector<std::shared_ptr<const TrackCache::KeyframeHashes>> held(tracklet.frames.size());
  std::vector<const TrackCache::KeyframeHashes*> parts(tracklet.frames.size());
  for (std::size_t i = 0; i < tracklet.frames.size(); ++i) {
    const contracts::TrackletFrame& tf = tracklet.frames[i];
    held[i] = caches.tracks->keyframe_hashes(static_cast<std::int64_t>(tf.keyframe), [&] {
      try {
        const contracts::Frame frame = dataset.frame(tf.keyframe, false);
        return keyframe_key_parts(frame, points, config.variants, {&dataset, tf.keyframe});
      } catch (const InputError&) {  // the run without the cache records the problem
        return TrackCache::KeyframeHashes(1 + config.variants.size());
      }
    });
    parts[i] = held[i].get();
  }
  std::vector<std::optional<Hash128>> keys(caches.run_cache_keys.size());
  for (std::size_t t = 0; t < config.trackers.size(); ++t)
    for (std::size_t v = 0; v < config.variants.size(); ++v) {
      const std::size_t s = t * config.variants.size() + v;
      if (caches.run_cache_keys[s])
        keys[s] = tracklet_cache_key(*caches.run_cache_keys[s], tracklet, parts, config.variants[v].cues ? std::optional(v) : std::nullopt);
    }
  return keys;
}

}  // namespace

TrackletRecords run_one_tracklet(const contracts::Dataset& dataset, const contracts::Tracklet& tracklet, std::size_t index,
                                 const ExperimentConfig& config, TrackletCaches& caches, bool strict) {
  TrackletRecords out;
  const std::size_t n_runs = config.trackers.size() * config.variants.size();
  std::vector<std::string> slots(n_runs);  // tracker-major
  const auto slot_of = [&](std::size_t t, std::size_t v) { return t * config.variants.size() + v; };
  const auto fail = [&](std::size_t t, std::size_t v, long frame, const std::string& message) {
    out.failures.push_back({index, tracklet.instance_token.str(), tracklet.category,
                            contracts::RunKey{config.trackers[t].label, config.variants[v].label}.label(), frame, message});
  };
  const bool points = reads_points(config);

  // 0. The track cache: the runs computed before with the same inputs are read (relabelled).
  std::vector<std::optional<Hash128>> keys(n_runs);
  std::vector<std::string> paths(n_runs);
  std::vector<bool> done(n_runs, false);
  std::size_t n_done = 0;
  // A tracker runs only with the variants it lists: the other slots are done (no records, no failure).
  for (std::size_t t = 0; t < config.trackers.size(); ++t)
    for (std::size_t v = 0; v < config.variants.size(); ++v)
      if (!config.trackers[t].runs_with(config.variants[v].label)) {
        done[slot_of(t, v)] = true;
        ++n_done;
      }
  if (caches.tracks) {
    keys = entry_keys(dataset, tracklet, config, caches, points);
    for (std::size_t t = 0; t < config.trackers.size(); ++t)
      for (std::size_t v = 0; v < config.variants.size(); ++v) {
        const std::size_t s = slot_of(t, v);
        if (done[s] || !keys[s]) continue;
        paths[s] = caches.tracks->entry_path(tracklet.instance_token.str(), *keys[s]);
        if (const auto hit = caches.tracks->load(paths[s], *keys[s], tracklet.frames.size())) {
          append_records(slots[s], tracklet, {config.trackers[t].label, config.variants[v].label},
                         run_vars(config.trackers[t], config.variants[v], config.reference), *hit);
          done[s] = true;
          ++n_done;
        }
      }
  }
  const auto finish = [&] {
    if (caches.tracks) {
      std::size_t stored = 0;
      for (std::size_t s = 0; s < n_runs; ++s) stored += done[s];
      caches.tracks->count_uncacheable(n_runs - stored);
    }
    for (const std::string& s : slots) out.records += s;
    // Failures in tracker-major order, as the records (the variant loop is outermost below).
    std::stable_sort(out.failures.begin(), out.failures.end(), [&](const Failure& a, const Failure& b) { return a.run < b.run; });
    return out;
  };
  if (n_done == n_runs) return finish();

  // 1. The raw frames (scans read once per keyframe while it stays in the cache).
  Frames raw;
  try {
    raw = each_frame(tracklet.frames.size(), [&](std::size_t i) {
      return caches.frames.get_or_make(static_cast<std::int64_t>(tracklet.frames[i].keyframe), -1,
                                       [&] { return read_frame(dataset, tracklet.frames[i], points); });
    });
  } catch (const FrameInputError& e) {
    if (strict) throw;
    for (std::size_t t = 0; t < config.trackers.size(); ++t)
      for (std::size_t v = 0; v < config.variants.size(); ++v)
        if (!done[slot_of(t, v)]) fail(t, v, static_cast<long>(e.frame()), frame_name(tracklet, e.frame()) + ": " + describe(e));
    return finish();
  }

  for (std::size_t v = 0; v < config.variants.size(); ++v) {
    const CueVariant& variant = config.variants[v];
    bool needed = false;
    for (std::size_t t = 0; t < config.trackers.size(); ++t) needed |= !done[slot_of(t, v)];
    if (!needed) continue;  // every tracker's records came from the track cache: no cues computed
    // 2. The variant's frames: the raw ones, or with its cues (computed once per keyframe while cached).
    Frames frames;
    try {
      frames = !variant.cues ? raw : each_frame(raw.size(), [&](std::size_t i) {
        const std::size_t keyframe = tracklet.frames[i].keyframe;
        return caches.frames.get_or_make(static_cast<std::int64_t>(keyframe), static_cast<int>(v),
                                         [&] { return add_cues(*raw[i], {&dataset, keyframe}, variant, caches.cues); });
      });
    } catch (const FrameInputError& e) {
      if (strict) throw;
      for (std::size_t t = 0; t < config.trackers.size(); ++t)
        if (!done[slot_of(t, v)]) fail(t, v, static_cast<long>(e.frame()), frame_name(tracklet, e.frame()) + ": " + describe(e));
      continue;
    }

    // 3. Every tracker on them (but those read from the track cache).
    for (std::size_t t = 0; t < config.trackers.size(); ++t) {
      const std::size_t s = slot_of(t, v);
      if (done[s]) continue;
      const TrackerRun& run = config.trackers[t];
      if (!run.runs_with(variant.label)) continue;
      const trackers::TrackerSpec& spec = trackers::registry().at(run.name);
      try {
        const std::unique_ptr<trackers::Tracker> tracker = spec.make(run.params, "config");
        const TrackletResult result = track(tracklet, frames, *tracker, config.reference, points);
        std::vector<CachedFrame> computed(result.frames.size());
        for (std::size_t k = 0; k < result.frames.size(); ++k)
          computed[k] = {result.frames[k].output.box, result.frames[k].points_in_gt_box};
        append_records(slots[s], tracklet, {run.label, variant.label}, run_vars(run, variant, config.reference), computed);
        if (keys[s]) {
          caches.tracks->store(paths[s], *keys[s], computed);
          done[s] = true;
        }
      } catch (const TrackletFrameError& e) {
        if (strict) throw InputError("", "", e.what());
        fail(t, v, static_cast<long>(e.frame()), e.what());
      } catch (const trackers::TrackerError& e) {
        if (strict) throw InputError("", "tracklet " + tracklet.instance_token.str(), e.what());
        fail(t, v, -1, "tracklet " + tracklet.instance_token.str() + ": " + e.what());
      }
    }
  }
  return finish();
}

CheckedConfig check_trackers_build(const ExperimentConfig& config) {
  for (std::size_t i = 0; i < config.trackers.size(); ++i) {
    const TrackerRun& run = config.trackers[i];
    try {
      (void)trackers::registry().at(run.name).make(run.params, "config");
    } catch (const trackers::TrackerError& e) {
      throw InputError("", "trackers[" + std::to_string(i) + "]", std::string("cannot be built: ") + e.what());
    }
  }
  return CheckedConfig(config);
}

RunOutcome run_experiment(const contracts::Dataset& dataset, const contracts::TrackletSet& set, const CheckedConfig& checked,
                          const std::string& out_dir, const RunOptions& options) {
  const ExperimentConfig& config = checked.config();
  RunOutcome outcome;
  const bool strict = options.strict || config.on_error == OnError::fail;
  std::vector<std::size_t> todo;
  Progress progress;
  for (std::size_t t = 0; t < set.tracklets.size(); ++t) {
    if (!options.shard.owns(t)) continue;
    outcome.tracklets.push_back(t);
    const long frames = static_cast<long>(set.tracklets[t].frames.size());
    progress.frames_total += frames;
    if (options.resume && has_part(out_dir, t)) {
      // A part that does not check out (edited, cut short, empty after a power loss) is computed
      // again, said once, instead of being used or failing every later resume.
      if (const std::string problem = part_problem(out_dir, t); !problem.empty()) {
        std::cerr << "sotbench: warning: " << problem << ": computing tracklet " << t << " again\n";
        std::error_code ec;
        std::filesystem::remove(part_path(out_dir, t), ec);
        ++outcome.recomputed;
        todo.push_back(t);
        continue;
      }
      ++outcome.resumed;
      progress.frames_resumed += frames;
    } else {
      todo.push_back(t);
    }
  }
  outcome.frames = progress.frames_total;
  progress.frames_done = progress.frames_resumed;
  progress.tracklets_total = outcome.tracklets.size();
  progress.tracklets_done = outcome.resumed;

  // Scene and time order: the tracklets running at once share keyframes (the cache's hits).
  // Parts are per tracklet and assembled in index order, so the order of work changes nothing.
  std::stable_sort(todo.begin(), todo.end(), [&](std::size_t a, std::size_t b) {
    const auto& ta = set.tracklets[a];
    const auto& tb = set.tracklets[b];
    const std::int64_t sa = ta.frames.empty() ? 0 : ta.frames.front().timestamp;
    const std::int64_t sb = tb.frames.empty() ? 0 : tb.frames.front().timestamp;
    return std::tie(ta.scene_name, sa) < std::tie(tb.scene_name, sb);
  });
  KeyframeCache cache(options.cache_bytes);
  TrackletCaches caches{cache, options.cue_cache, options.track_cache, {}};
  if (options.track_cache) {
    const bool points = reads_points(config);
    for (const TrackerRun& run : config.trackers)
      for (const CueVariant& variant : config.variants) caches.run_cache_keys.push_back(run_cache_key(run, variant, config, points));
  }
  std::mutex report;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  const auto start = std::chrono::steady_clock::now();
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    // Each worker takes the next tracklet in that order (a shared counter, not a split range).
    const int workers = arena.max_concurrency();
    tbb::parallel_for(0, workers, [&](int) {
      try {
        for (std::size_t k = next++; k < todo.size() && !stop; k = next++) {
          const std::size_t t = todo[k];
          const contracts::Tracklet& tracklet = set.tracklets[t];
          const TrackletRecords r = run_one_tracklet(dataset, tracklet, t, config, caches, strict);
          write_part(out_dir, t, tracklet.instance_token.str(), r.failures, r.records);
          std::lock_guard lock(report);
          progress.frames_done += static_cast<long>(tracklet.frames.size());
          ++progress.tracklets_done;
          progress.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          if (options.progress) options.progress(progress);
        }
      } catch (...) {
        stop = true;
        throw;
      }
    });
  });
  outcome.cache_hits = cache.hits();
  outcome.cache_misses = cache.misses();
  if (options.track_cache) {
    outcome.track_cache = options.track_cache->stats();
    write_track_cache_summary(out_dir, options.track_cache->folder(), todo.size() * config.trackers.size() * config.variants.size(),
                              *outcome.track_cache);
  }
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  outcome.files = assemble(out_dir, outcome.tracklets, std::vector<std::string>(outcome.tracklets.size(), out_dir));
  return outcome;
}

}  // namespace sot::runner

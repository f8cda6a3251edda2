#include "src/runner/run_experiment.hpp"

#include <algorithm>
#include <atomic>
#include <tuple>
#include <chrono>
#include <mutex>
#include <optional>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "datasets/nuscenes/frames.hpp"
#include "src/contracts/records.hpp"
#include "src/core/error.hpp"
#include "src/cues/keyframes.hpp"
#include "src/runner/cue_variant.hpp"
#include "src/trackers/registry.hpp"

namespace sot::runner {

namespace {

bool reads_points(const ExperimentConfig& config) {
  if (config.any_points()) return true;
  for (const CueVariant& v : config.variants)
    if (v.cues) return true;
  return false;
}

std::string frame_where(const nuscenes::Tracklet& t, std::size_t i) {
  return "tracklet " + t.instance_token.str() + " frame " + std::to_string(i) + " (sample " + t.frames[i].sample_token.str() + ")";
}

// The message of an InputError as the CLI prints it (file: where: problem).
std::string describe(const InputError& e) { return e.what(); }

}  // namespace

std::vector<std::vector<cues::OracleBox>> oracle_boxes_by_sample(const nuscenes::Dataset& dataset, const ExperimentConfig& config) {
  bool oracle = false;
  for (const CueVariant& v : config.variants) oracle |= v.cues && v.masks.kind == cues::MaskSource::Kind::oracle;
  std::vector<std::vector<cues::OracleBox>> out;
  if (!oracle) return out;
  out.resize(dataset.tables().sample.size());
  std::vector<std::string> scenes;
  for (const auto& s : dataset.tables().scene) scenes.push_back(s.name);
  for (const cues::CueKeyframe& k : cues::cue_keyframes(dataset, scenes))
    out[static_cast<std::size_t>(k.frame.sample)] = cues::oracle_boxes(k);
  return out;
}

TrackletRecords run_one_tracklet(const nuscenes::Dataset& dataset, const nuscenes::Tracklet& tracklet, std::size_t index,
                                 const ExperimentConfig& config, const std::vector<std::vector<cues::OracleBox>>& boxes_by_sample,
                                 KeyframeCache& cache, cues::CueCache* cue_cache, bool strict) {
  TrackletRecords out;
  const std::size_t n_runs = config.trackers.size() * config.variants.size();
  std::vector<std::string> slots(n_runs);  // tracker-major
  const auto slot = [&](std::size_t t, std::size_t v) -> std::string& { return slots[t * config.variants.size() + v]; };
  const auto fail = [&](std::size_t t, std::size_t v, long frame, const std::string& message) {
    out.failures.push_back({index, tracklet.instance_token.str(), tracklet.category,
                            contracts::RunKey{config.trackers[t].label, config.variants[v].label}.label(), frame, message});
  };

  // 1. The raw frames (scans read once per keyframe while it stays in the cache).
  const bool points = reads_points(config);
  const nuscenes::FrameOptions frame_options{.load_points = points};
  std::vector<std::shared_ptr<const contracts::Frame>> raw(tracklet.frames.size());
  std::size_t i = 0;
  try {
    for (; i < tracklet.frames.size(); ++i)
      raw[i] = cache.get_or_make(tracklet.frames[i].sample, -1,
                                 [&] { return nuscenes::make_frame(dataset, tracklet.frames[i], frame_options); });
  } catch (const InputError& e) {
    if (strict) throw;
    for (std::size_t t = 0; t < config.trackers.size(); ++t)
      for (std::size_t v = 0; v < config.variants.size(); ++v)
        if (config.trackers[t].runs_with(config.variants[v].label))
          fail(t, v, static_cast<long>(i), frame_where(tracklet, i) + ": " + describe(e));
    return out;
  }

  static const std::vector<cues::OracleBox> kNoBoxes;
  for (std::size_t v = 0; v < config.variants.size(); ++v) {
    const CueVariant& variant = config.variants[v];
    if (std::none_of(config.trackers.begin(), config.trackers.end(), [&](const TrackerRun& r) { return r.runs_with(variant.label); }))
      continue;  // no tracker runs with this variant: its cues are not computed
    // 2. The variant's frames: the raw ones, or with its cues (computed once per keyframe while cached).
    std::vector<std::shared_ptr<const contracts::Frame>> held = raw;
    std::size_t f = 0;
    try {
      if (variant.cues && points)
        for (; f < held.size(); ++f) {
          const auto sample = static_cast<std::size_t>(tracklet.frames[f].sample);
          held[f] = cache.get_or_make(tracklet.frames[f].sample, static_cast<int>(v), [&] {
            contracts::Frame frame = *raw[f];
            add_variant_cues(frame, variant, boxes_by_sample.empty() ? kNoBoxes : boxes_by_sample[sample], cue_cache);
            return frame;
          });
        }
    } catch (const InputError& e) {
      if (strict) throw;
      for (std::size_t t = 0; t < config.trackers.size(); ++t)
        if (config.trackers[t].runs_with(variant.label)) fail(t, v, static_cast<long>(f), frame_where(tracklet, f) + ": " + describe(e));
      continue;
    }
    std::vector<const contracts::Frame*> frames(held.size());
    for (std::size_t k = 0; k < held.size(); ++k) frames[k] = held[k].get();

    // 3. Every tracker on them.
    for (std::size_t t = 0; t < config.trackers.size(); ++t) {
      const TrackerRun& run = config.trackers[t];
      if (!run.runs_with(variant.label)) continue;
      const trackers::TrackerSpec& spec = trackers::registry().at(run.name);
      const contracts::RunKey key{run.label, variant.label};
      const contracts::VarSet vars = run_vars(run, variant, config.reference);
      try {
        const std::unique_ptr<trackers::Tracker> tracker = spec.make(run.params, "config");
        const TrackletResult result = track_frames(tracklet, frames, *tracker, config.reference, points);
        std::string& text = slot(t, v);
        for (std::size_t k = 0; k < result.frames.size(); ++k) {
          contracts::TrackRecordOut r;
          r.run = key;
          r.vars = vars;
          r.tracklet = tracklet.instance_token;
          r.sample = tracklet.frames[k].sample_token;
          r.box = result.frames[k].output.box;
          r.num_points_with_cues = result.frames[k].points_in_gt_box;
          text += contracts::format_record_jsonl(r);
          text += '\n';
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
  for (const std::string& s : slots) out.records += s;
  // Failures in tracker-major order, as the records (the variant loop is outermost above).
  std::stable_sort(out.failures.begin(), out.failures.end(), [&](const Failure& a, const Failure& b) { return a.run < b.run; });
  return out;
}

RunOutcome run_experiment(const nuscenes::Dataset& dataset, const nuscenes::TrackletSet& set, const ExperimentConfig& config,
                          const std::string& out_dir, const RunOptions& options) {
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
  const auto boxes = oracle_boxes_by_sample(dataset, config);
  KeyframeCache cache(options.cache_bytes);
  std::optional<cues::CueCache> cue_cache;
  if (!options.cue_cache.empty()) cue_cache.emplace(options.cue_cache);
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
          const nuscenes::Tracklet& tracklet = set.tracklets[t];
          const TrackletRecords r = run_one_tracklet(dataset, tracklet, t, config, boxes, cache, cue_cache ? &*cue_cache : nullptr, strict);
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
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  outcome.files = assemble(out_dir, outcome.tracklets, std::vector<std::string>(outcome.tracklets.size(), out_dir));
  return outcome;
}

}  // namespace sot::runner

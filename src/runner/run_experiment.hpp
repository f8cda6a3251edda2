#pragma once
// The experiment runner: every tracker x cue variant of a config over the tracklets of a
// selection (or of one shard of it), in parallel over tracklets (oneTBB) with results that do not
// depend on the thread count. Each tracklet's frames are read once; each cue variant's cues are
// computed once per frame and shared by every tracker; each tracker gets a fresh instance per
// tracklet and variant. A finished tracklet is one part file of the run folder (run_folder.hpp),
// so --resume skips it. The runner does not evaluate: the app hands predictions.jsonl to the
// engine (src/cli/cmd_run.cpp).
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "src/contracts/dataset.hpp"
#include "src/cues/cache.hpp"
#include "src/runner/experiment_config.hpp"
#include "src/runner/keyframe_cache.hpp"
#include "src/runner/run_folder.hpp"
#include "src/runner/track_cache.hpp"

namespace sot::runner {

struct Progress {
  long frames_done = 0, frames_total = 0;   ///< tracklet frames of this run (resumed ones count as done)
  long frames_resumed = 0;                  ///< of which done by an earlier run
  std::size_t tracklets_done = 0, tracklets_total = 0;
  double seconds = 0;                       ///< since the start of this run
};

struct RunOptions {
  int threads = 0;       ///< 0 = all hardware threads; results do not depend on it
  bool resume = false;   ///< reuse the folder's finished tracklets
  bool strict = false;   ///< the first failure stops the run (also the config's on_error: fail)
  Shard shard;
  /// Memory budget of the frames kept for other tracklets (KeyframeCache) [bytes].
  std::size_t cache_bytes = std::size_t{256} << 20;
  /// The cue cache (cues::CueCache) shared by later runs, opened by the caller; null = none.
  /// Changes no result.
  cues::CueCache* cue_cache = nullptr;
  /// The track cache (TrackCache) shared by later runs and other experiments, opened by the caller:
  /// a tracklet x tracker run x variant already computed with the same inputs is read, not
  /// tracked; null = none. Changes no result.
  TrackCache* track_cache = nullptr;
  /// Called after each tracklet (from worker threads, one call at a time).
  using ProgressFn = std::function<void(const Progress&)>;
  ProgressFn progress;
};

struct RunOutcome {
  Assembled files;                 ///< predictions.jsonl, failures.json
  std::vector<std::size_t> tracklets;  ///< the tracklet indices of this shard
  std::size_t resumed = 0;         ///< tracklets finished by an earlier run
  std::size_t recomputed = 0;      ///< tracklets whose part from an earlier run was unsound (read_part)
  long frames = 0;                 ///< tracklet frames of this shard
  double seconds = 0;              ///< wall time of the tracklet loop
  std::size_t cache_hits = 0, cache_misses = 0;  ///< frames (raw or with a variant's cues) reused / made
  std::optional<TrackCacheStats> track_cache;    ///< with RunOptions::track_cache: its counts in this run
};

/// A config whose every tracker was built once and dropped: what check_trackers_build gives back,
/// and what run_experiment takes, so the trackers are built and checked once, by the caller, before
/// it makes the run folder (a config that builds no tracker leaves nothing behind). It refers to
/// the config, which must outlive it.
class CheckedConfig {
 public:
  const ExperimentConfig& config() const { return *config_; }

 private:
  explicit CheckedConfig(const ExperimentConfig& config) : config_(&config) {}
  friend CheckedConfig check_trackers_build(const ExperimentConfig& config);
  const ExperimentConfig* config_;
};

/// Builds each tracker of the config once and drops it: InputError "trackers[i]: cannot be built:
/// ..." for one that cannot be (parameters that build no tracker, weights that do not load),
/// whatever on_error says: never a failure per tracklet that `skip` would turn into a damaged report.
CheckedConfig check_trackers_build(const ExperimentConfig& config);

/// Runs the checked experiment into `out_dir` (prepared with run_header(to_json(config), ...)).
/// Throws InputError for a folder that cannot be used and, when strict, for the first failure (a
/// bad scan or mask file, a tracker that throws or returns a non-finite box) naming the tracklet,
/// the frame and the problem. A part of an earlier run that does not check out is computed again.
RunOutcome run_experiment(const contracts::Dataset& dataset, const contracts::TrackletSet& set, const CheckedConfig& checked,
                          const std::string& out_dir, const RunOptions& options);

/// The records of one tracklet for every tracker x variant (tracker-major, then variant, then
/// frame), and its failures: what one part file holds. Used by run_experiment and the tests.
struct TrackletRecords {
  std::string records;  ///< JSON lines, each ending in '\n'
  std::vector<Failure> failures;
};
/// The caches a tracklet's work goes through (`cues` and `tracks` may be null).
struct TrackletCaches {
  KeyframeCache& frames;
  cues::CueCache* cues = nullptr;
  TrackCache* tracks = nullptr;
  std::vector<std::optional<Hash128>> run_cache_keys;  ///< with `tracks`: run_cache_key() of each tracker x variant, tracker-major
};
TrackletRecords run_one_tracklet(const contracts::Dataset& dataset, const contracts::Tracklet& tracklet, std::size_t index,
                                 const ExperimentConfig& config, TrackletCaches& caches, bool strict);

/// Writes <dir>/track_cache.json: the cache folder, the tracklet x runs this run did (resumed
/// tracklets not counted) and the cache's counts (TrackCacheStats).
void write_track_cache_summary(const std::string& dir, const std::string& folder, std::size_t runs, const TrackCacheStats& stats);

}  // namespace sot::runner

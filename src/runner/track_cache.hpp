#pragma once
// The track cache (`sotbench run --track-cache DIR`): one file per tracklet x tracker run x cue
// variant holding the tracker's boxes and the GT-box point counts of every frame, so a later run,
// or another experiment that repeats the run (the paper's tables share many), reads them instead
// of tracking again. Labels are not part of an entry: the records are written with the asking
// run's tracker and variant labels.
//
// The key is a 128-bit content hash (ContentHash) of everything the records depend on
// (src/runner/README.md "Track cache"): the entry format; the running program (the bytes of
// /proc/self/exe and the path, size and mtime of every shared library it has mapped, its modules
// loaded first, so a rebuild or a library upgrade invalidates every entry); the tracker's name, normalised parameters and the
// bytes of every file they name (TrackerSpec::file_params); the variant's normalised cue
// configuration (seed included), mask source and resolution; the reference mode; the experiment
// seed; whether the run reads the scans; the tracklet's token, category and every frame's tokens,
// timestamp, GT box and sensor geometry (contracts::frame_inputs_hash); the bytes of every scan (when read) and the mask
// fingerprint of every frame (masks::mask_fingerprint: the mask files' bytes, or the oracle boxes).
// A stale entry therefore cannot be read. Trackers whose spec says `cacheable = false` (external:
// the client program can change behind the cache) are never looked up nor stored.
//
// Entries live in the one keyed entry store (src/core/cache.hpp, written atomically); an entry that
// is truncated, corrupt (checksum), of another format or key, or of another frame count is
// recomputed and rewritten, never trusted.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "src/contracts/dataset.hpp"
#include "src/contracts/frame.hpp"
#include "src/core/box.hpp"
#include "src/core/cache.hpp"
#include "src/core/content_hash.hpp"
#include "src/cues/keyframe_cues.hpp"
#include "src/runner/experiment_config.hpp"

namespace sot::runner {

/// Version of the entry layout and of the key's recipe; bump it when either changes.
inline constexpr std::uint32_t kTrackCacheFormat = 1;

/// What a record of one frame holds apart from its labels and tokens.
struct CachedFrame {
  Box box;
  int num_points_with_cues = -1;  ///< -1: not counted (the scans were not read)
};

/// An entry file's bytes (header: magic "SOTTRACK", format, key, payload bytes, checksum; payload:
/// frame count, then per frame the box's 10 doubles and the point count), and back. decode returns
/// nothing when the bytes are not a complete, intact entry of `key` with `frames` frames.
std::string encode_track_entry(const Hash128& key, const std::vector<CachedFrame>& frames);
std::optional<std::vector<CachedFrame>> decode_track_entry(std::string_view bytes, const Hash128& key, std::size_t frames);

struct TrackCacheStats {
  std::size_t hits = 0;        ///< tracklet x runs read from an entry
  std::size_t stored = 0;      ///< tracklet x runs computed and stored (entries missing, stale or corrupt)
  std::size_t rejected = 0;    ///< entries found truncated or corrupt, recomputed (counted in stored too)
  std::size_t uncacheable = 0; ///< tracklet x runs run without the cache (a tracker never cached, an input that could not be read, a failure)
  std::size_t store_failures = 0; ///< computed tracklet x runs whose entry could not be written (a full or read-only disk)
};

/// The part of the key shared by every tracklet of one tracker run x variant: format, program,
/// tracker name, normalised parameters and the bytes of the files they name, the variant (cue
/// configuration, mask source, resolution), reference mode, experiment seed and `points` (the run
/// reads the scans). Nothing when the tracker is never cached or a named file cannot be read
/// (the run then goes without the cache and the tracker reports the file itself).
std::optional<Hash128> run_cache_key(const TrackerRun& run, const CueVariant& variant, const ExperimentConfig& config, bool points);

/// The key ingredients of one keyframe, from its frame without points: [0] its inputs
/// (contracts::frame_inputs_hash), with the scan's bytes when `points`; [1 + v] the mask fingerprint of variant v (for a
/// variant with cues on; nothing for cues off), its oracle boxes looked up through `origin`. An
/// element is nothing when its input cannot be read (a missing scan or mask file: the normal run
/// then records the failure).
std::vector<std::optional<Hash128>> keyframe_key_parts(const contracts::Frame& frame, bool points,
                                                             const std::vector<CueVariant>& variants, const cues::KeyframeOrigin& origin);

/// The key of one tracklet x run: the run key, the tracklet's token and category, and per frame
/// its sample and annotation tokens, timestamp, GT box, point count, distance and the keyframe's
/// ingredients (`parts[i]` of frame i: [0] and, for a variant with cues, [1 + variant]).
/// Nothing when an ingredient is missing.
std::optional<Hash128> tracklet_cache_key(const Hash128& run, const contracts::Tracklet& tracklet,
                                              const std::vector<const std::vector<std::optional<Hash128>>*>& parts,
                                              std::optional<std::size_t> variant);

class TrackCache {
 public:
  /// The cache folder, created and probed now (sot::EntryStore). InputError when `folder` is empty,
  /// is not a folder, or cannot be created or written (naming it and the system's reason).
  explicit TrackCache(std::string folder);

  /// <folder>/<program identity>/<first two hex digits of the key>/<tracklet token>-<key hex>.track
  /// (sot::program_cache_part)
  std::string entry_path(const std::string& tracklet_token, const Hash128& key) const;
  /// The entry's frames; nothing when the file is missing or not an intact entry of `key` with
  /// `frames` frames (counted as rejected when it exists but is not).
  std::optional<std::vector<CachedFrame>> load(const std::string& path, const Hash128& key, std::size_t frames);
  /// Writes the entry atomically; a write that fails is a miss, counted (stats().store_failures),
  /// the first one warned about, never an error.
  void store(const std::string& path, const Hash128& key, const std::vector<CachedFrame>& frames);
  void count_uncacheable(std::size_t n = 1) { uncacheable_ += n; }

  /// Per-keyframe key ingredients, computed once per run (the scans' and masks' bytes are read once
  /// per keyframe, not once per tracklet): `make` is called outside the lock; nothing = an input
  /// could not be read (the tracklets of that keyframe are run without the cache).
  using KeyframeHashes = std::vector<std::optional<Hash128>>;
  std::shared_ptr<const KeyframeHashes> keyframe_hashes(std::int64_t sample, const std::function<KeyframeHashes()>& make);

  const std::string& folder() const { return store_.folder(); }
  TrackCacheStats stats() const;

 private:
  EntryStore store_;
  std::atomic<std::size_t> uncacheable_{0};
  std::mutex memo_mutex_;
  std::unordered_map<std::int64_t, std::shared_ptr<const KeyframeHashes>> memo_;
};

}  // namespace sot::runner

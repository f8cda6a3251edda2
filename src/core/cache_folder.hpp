#pragma once
// What the two caches (the cue cache, src/cues/cache.hpp, and the track cache,
// src/runner/track_cache.hpp) share about their folder: it is probed before any work, and a
// write that fails during a run is a miss, counted, with one warning line, never a failure of the
// tracklet or an abort of the run (the result is the same, only slower the next time).
#include <atomic>
#include <cstddef>
#include <string>
#include <string_view>

namespace sot {

/// Creates `folder` and writes and removes a probe file in it. InputError naming the folder and
/// the system's reason when it is not a folder, cannot be created or cannot be written (a
/// read-only file system, no permission). `what` names the cache in messages ("cue cache").
void probe_cache_folder(const std::string& folder, std::string_view what);

/// Counts a cache's failed writes; the first one prints one line on stderr.
class CacheWriteFaults {
 public:
  explicit CacheWriteFaults(std::string what) : what_(std::move(what)) {}
  /// Records one failed write; `reason` is the error's message (it names the file).
  void record(const std::string& reason) noexcept;
  std::size_t count() const { return count_.load(); }

 private:
  std::string what_;
  std::atomic<std::size_t> count_{0};
};

}  // namespace sot

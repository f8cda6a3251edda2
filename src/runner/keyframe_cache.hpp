#pragma once
// A bounded in-memory cache of the frames of a run: a keyframe is shared by the tracklets of every
// object in it (on the mini preset 11,523 tracklet frames come from 400 keyframes), so its scan is
// read, and its cues computed, once per cue variant while the tracklets around it run. Least
// recently used frames are dropped beyond the byte budget. An entry is a pure function of the
// keyframe and the variant, so the cache never changes a result, whatever the thread count.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <utility>

#include "src/contracts/frame.hpp"

namespace sot::runner {

class KeyframeCache {
 public:
  /// budget_bytes: estimated memory of the frames kept (0: keep none).
  explicit KeyframeCache(std::size_t budget_bytes) : budget_(budget_bytes) {}

  /// The frame of (sample, variant): from the cache, or made by `make` (outside the lock; two
  /// threads may make the same frame once each, with identical results). `variant` -1 = raw.
  std::shared_ptr<const contracts::Frame> get_or_make(std::int64_t sample, int variant,
                                                      const std::function<contracts::Frame()>& make);

  std::size_t hits() const;
  std::size_t misses() const;

 private:
  using Key = std::pair<std::int64_t, int>;
  struct Entry {
    std::shared_ptr<const contracts::Frame> frame;
    std::size_t bytes = 0;
    std::list<Key>::iterator position;
  };
  std::size_t budget_, used_ = 0, hits_ = 0, misses_ = 0;
  mutable std::mutex mutex_;
  std::list<Key> lru_;  ///< most recent first
  std::map<Key, Entry> entries_;
};

/// Estimated bytes of a frame (its point clouds and cameras).
std::size_t frame_bytes(const contracts::Frame& frame);

}  // namespace sot::runner

#include "src/runner/keyframe_cache.hpp"

namespace sot::runner {

std::size_t frame_bytes(const contracts::Frame& f) {
  // xyz (3 doubles), intensity and ring per point of both clouds, the source flags, the cameras.
  const auto points = static_cast<std::size_t>(f.sensor_points.size() + f.points.size());
  return points * 40 + f.source.size() + f.cameras.size() * 512 + 1024;
}

std::shared_ptr<const contracts::Frame> KeyframeCache::get_or_make(std::int64_t sample, int variant,
                                                                   const std::function<contracts::Frame()>& make) {
  const Key key{sample, variant};
  {
    std::lock_guard lock(mutex_);
    if (const auto it = entries_.find(key); it != entries_.end()) {
      lru_.splice(lru_.begin(), lru_, it->second.position);
      ++hits_;
      return it->second.frame;
    }
    ++misses_;
  }
  auto frame = std::make_shared<const contracts::Frame>(make());
  const std::size_t bytes = frame_bytes(*frame);
  std::lock_guard lock(mutex_);
  if (bytes > budget_ || entries_.count(key)) return frame;
  lru_.push_front(key);
  entries_.emplace(key, Entry{frame, bytes, lru_.begin()});
  used_ += bytes;
  while (used_ > budget_ && !lru_.empty()) {
    const auto it = entries_.find(lru_.back());
    used_ -= it->second.bytes;
    entries_.erase(it);
    lru_.pop_back();
  }
  return frame;
}

std::size_t KeyframeCache::hits() const {
  std::lock_guard lock(mutex_);
  return hits_;
}

std::size_t KeyframeCache::misses() const {
  std::lock_guard lock(mutex_);
  return misses_;
}

}  // namespace sot::runner

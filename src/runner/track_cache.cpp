// The track cache's key, entry files and folder. Entry layout (little-endian; src/runner/README.md):
//   header  the one cache entry header (src/core/cache.hpp), magic "SOTTRACK"
//   payload u32 frames; per frame f64 centre xyz, f64 wlh, f64 quaternion xyzw, i32 points in the GT box
// Doubles stay 64-bit so cached boxes are written bit for bit as computed ones.
#include "src/runner/track_cache.hpp"

#include <filesystem>

#include "src/core/atomic_file.hpp"
#include "src/core/cache.hpp"
#include "src/core/error.hpp"
#include "src/masks/mask_source.hpp"
#include "src/core/program_identity.hpp"
#include "src/trackers/registry.hpp"

namespace sot::runner {
namespace {

constexpr CacheMagic kMagic = {'S', 'O', 'T', 'T', 'R', 'A', 'C', 'K'};
constexpr std::size_t kFrameBytes = 10 * 8 + 4;

void add_box(ContentHash& h, const Box& b) {
  h.add_matrix(b.center).add_matrix(b.wlh).add_matrix(b.orientation.coeffs());
}

}  // namespace

std::optional<Hash128> run_cache_key(const TrackerRun& run, const CueVariant& variant, const ExperimentConfig& config, bool points) {
  const trackers::TrackerSpec& spec = trackers::registry().at(run.name);
  if (!spec.cacheable) return std::nullopt;
  ContentHash h;
  h.add_string("sotbench track cache").add_u64(kTrackCacheFormat);
  h.add_hash(program_identity());
  h.add_string(run.name).add_string(run.params.dump());  // nlohmann::json sorts keys: one spelling per parameter set
  for (const auto& [key, path] : spec.named_files(run.params)) {
    h.add_string(key).add_string(path);
    if (path.empty()) continue;
    try {
      h.add_string(read_file(path));
    } catch (const InputError&) {  // the tracker names the problem when it is made
      return std::nullopt;
    }
  }
  h.add_u64(variant.cues ? 1 : 0);
  if (variant.cues && variant.points.from_files()) {
    h.add_string("virtual points from files");  // their content and settings are in each keyframe's part
  } else if (variant.cues) {
    h.add_string(cues::to_json(variant.config).dump()).add_string(variant.masks.name());
    h.add_u64(static_cast<std::uint64_t>(variant.masks.width)).add_u64(static_cast<std::uint64_t>(variant.masks.height));
    // The mask set (also in the name): files@800x450 is another segmentor run than files.
    h.add_u64(static_cast<std::uint64_t>(variant.masks.set_width)).add_u64(static_cast<std::uint64_t>(variant.masks.set_height));
  }
  h.add_string(reference_mode_name(config.reference));
  h.add_u64(config.seed);
  h.add_u64(points ? 1 : 0);
  return h.digest();
}

std::vector<std::optional<Hash128>> keyframe_key_parts(const contracts::Frame& frame, bool points,
                                                             const std::vector<CueVariant>& variants, const cues::KeyframeOrigin& origin) {
  std::vector<std::optional<Hash128>> parts(1 + variants.size());
  ContentHash h;
  h.add_hash(contracts::frame_inputs_hash(frame));
  bool readable = true;
  if (points) {
    // The scan's bytes: 0.77 ms of CPU for a real 34,688-point scan (bench_track_cache), once per keyframe and run.
    try {
      h.add_string(read_file(frame.lidar_path));
    } catch (const InputError&) {
      readable = false;
    }
  }
  if (readable) parts[0] = h.digest();
  for (std::size_t v = 0; v < variants.size(); ++v) {
    if (!variants[v].cues) continue;
    try {
      parts[1 + v] = variants[v].points.from_files()
                         ? cues::virtual_points_fingerprint(frame, variants[v].points)
                         : masks::mask_fingerprint(frame, variants[v].masks, cues::mask_boxes(origin, variants[v].masks));
    } catch (const InputError&) {
    } catch (const std::filesystem::filesystem_error&) {
    }
  }
  return parts;
}

std::optional<Hash128> tracklet_cache_key(const Hash128& run, const contracts::Tracklet& tracklet,
                                              const std::vector<const std::vector<std::optional<Hash128>>*>& parts,
                                              std::optional<std::size_t> variant) {
  if (parts.size() != tracklet.frames.size()) return std::nullopt;
  ContentHash h;
  h.add_hash(run);
  h.add_string(tracklet.instance_token.str()).add_string(tracklet.category).add_u64(tracklet.frames.size());
  for (std::size_t i = 0; i < tracklet.frames.size(); ++i) {
    const contracts::TrackletFrame& f = tracklet.frames[i];
    h.add_string(f.sample_token.str()).add_string(f.annotation_token.str()).add_u64(static_cast<std::uint64_t>(f.timestamp));
    add_box(h, f.gt_box);
    h.add_u64(static_cast<std::uint64_t>(f.num_lidar_pts)).add_double(f.ego_distance);
    const auto& p = *parts[i];
    if (!p[0]) return std::nullopt;
    h.add_hash(*p[0]);
    if (variant) {
      if (*variant + 1 >= p.size() || !p[*variant + 1]) return std::nullopt;
      h.add_hash(*p[*variant + 1]);
    }
  }
  return h.digest();
}

namespace {

std::string encode_payload(const std::vector<CachedFrame>& frames) {
  std::string payload;
  append_bytes(payload, static_cast<std::uint32_t>(frames.size()));
  for (const CachedFrame& f : frames) {
    for (int i = 0; i < 3; ++i) append_bytes(payload, f.box.center[i]);
    for (int i = 0; i < 3; ++i) append_bytes(payload, f.box.wlh[i]);
    for (int i = 0; i < 4; ++i) append_bytes(payload, f.box.orientation.coeffs()[i]);
    append_bytes(payload, static_cast<std::int32_t>(f.num_points_with_cues));
  }
  return payload;
}

std::optional<std::vector<CachedFrame>> decode_payload(std::string_view payload, std::size_t frames) {
  if (payload.size() < 4) return std::nullopt;
  std::size_t at = 0;
  const auto count = read_bytes<std::uint32_t>(payload, at);
  if (count != frames || payload.size() != 4 + std::size_t{count} * kFrameBytes) return std::nullopt;
  std::vector<CachedFrame> out(count);
  for (CachedFrame& f : out) {
    for (int i = 0; i < 3; ++i) f.box.center[i] = read_bytes<double>(payload, at);
    for (int i = 0; i < 3; ++i) f.box.wlh[i] = read_bytes<double>(payload, at);
    for (int i = 0; i < 4; ++i) f.box.orientation.coeffs()[i] = read_bytes<double>(payload, at);
    f.num_points_with_cues = read_bytes<std::int32_t>(payload, at);
  }
  return out;
}

}  // namespace

std::string encode_track_entry(const Hash128& key, const std::vector<CachedFrame>& frames) {
  return encode_cache_entry(kMagic, kTrackCacheFormat, key, encode_payload(frames));
}

std::optional<std::vector<CachedFrame>> decode_track_entry(std::string_view bytes, const Hash128& key, std::size_t frames) {
  const std::optional<std::string_view> entry = decode_cache_entry(bytes, kMagic, kTrackCacheFormat, key);
  if (!entry) return std::nullopt;
  return decode_payload(*entry, frames);
}

TrackCache::TrackCache(std::string folder)
    : store_(std::move(folder), {"track cache", kMagic, kTrackCacheFormat, ".track", true}) {}

std::string TrackCache::entry_path(const std::string& tracklet_token, const Hash128& key) const {
  return store_.entry_path(tracklet_token, key);
}

std::optional<std::vector<CachedFrame>> TrackCache::load(const std::string& path, const Hash128& key, std::size_t frames) {
  const std::optional<std::string> payload = store_.load(path, key);
  if (!payload) return std::nullopt;
  std::optional<std::vector<CachedFrame>> out = decode_payload(*payload, frames);
  if (!out) store_.reject_loaded();
  return out;
}

void TrackCache::store(const std::string& path, const Hash128& key, const std::vector<CachedFrame>& frames) {
  (void)store_.store(path, key, encode_payload(frames));
}

std::shared_ptr<const TrackCache::KeyframeHashes> TrackCache::keyframe_hashes(std::int64_t sample,
                                                                              const std::function<KeyframeHashes()>& make) {
  {
    const std::lock_guard lock(memo_mutex_);
    if (const auto it = memo_.find(sample); it != memo_.end()) return it->second;
  }
  auto made = std::make_shared<const KeyframeHashes>(make());  // outside the lock: two workers may make it once each
  const std::lock_guard lock(memo_mutex_);
  return memo_.try_emplace(sample, std::move(made)).first->second;
}

TrackCacheStats TrackCache::stats() const {
  const EntryStoreStats s = store_.stats();
  return {s.hits, s.stored, s.rejected, uncacheable_.load(), s.store_failures};
}

}  // namespace sot::runner

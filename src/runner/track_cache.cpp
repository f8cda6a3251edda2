// The track cache's key, entry files and folder. Entry layout (little-endian; src/runner/README.md):
//   header  the one cache entry header (src/core/cache.hpp), magic "SOTTRACK"
//   payload u32 frames; per frame f64 centre xyz, f64 wlh, f64 quaternion xyzw, i32 points in the GT box
// Doubles stay 64-bit so cached boxes are written bit for bit as computed ones.
#include "src/runner/track_cache.hpp"

#include <filesystem>
#include <fstream>

#include "src/core/atomic_file.hpp"
#include "src/core/cache.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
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

void add_transform(ContentHash& h, const Transform& t) { h.add_matrix(t.matrix()); }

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
  if (variant.cues) {
    h.add_string(cues::to_json(variant.config).dump()).add_string(variant.masks.name());
    h.add_u64(static_cast<std::uint64_t>(variant.masks.width)).add_u64(static_cast<std::uint64_t>(variant.masks.height));
  }
  h.add_string(reference_mode_name(config.reference));
  h.add_u64(config.seed);
  h.add_u64(points ? 1 : 0);
  return h.digest();
}

std::vector<std::optional<Hash128>> keyframe_key_parts(const contracts::Frame& frame, bool points,
                                                             const std::vector<CueVariant>& variants,
                                                             const std::vector<masks::OracleBox>& sample_boxes) {
  std::vector<std::optional<Hash128>> parts(1 + variants.size());
  ContentHash h;
  h.add_string(frame.sample_token.str()).add_string(frame.lidar_token.str()).add_u64(static_cast<std::uint64_t>(frame.timestamp));
  h.add_string(frame.lidar_path);
  add_transform(h, frame.lidar2ego);
  add_transform(h, frame.ego2global);
  h.add_u64(frame.cameras.size());
  for (const contracts::CameraView& cam : frame.cameras) {
    h.add_string(cam.channel).add_string(cam.sample_data_token.str()).add_u64(static_cast<std::uint64_t>(cam.timestamp));
    h.add_matrix(cam.intrinsic);
    add_transform(h, cam.sensor2ego);
    add_transform(h, cam.ego2global);
    h.add_u64(static_cast<std::uint64_t>(cam.width)).add_u64(static_cast<std::uint64_t>(cam.height));
    h.add_string(cam.image_path).add_string(cam.mask_path);
  }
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
      parts[1 + v] = masks::mask_fingerprint(frame, variants[v].masks, sample_boxes);
    } catch (const InputError&) {
    }
  }
  return parts;
}

std::optional<Hash128> tracklet_cache_key(const Hash128& run, const nuscenes::Tracklet& tracklet,
                                              const std::vector<const std::vector<std::optional<Hash128>>*>& parts,
                                              std::optional<std::size_t> variant) {
  if (parts.size() != tracklet.frames.size()) return std::nullopt;
  ContentHash h;
  h.add_hash(run);
  h.add_string(tracklet.instance_token.str()).add_string(tracklet.category).add_u64(tracklet.frames.size());
  for (std::size_t i = 0; i < tracklet.frames.size(); ++i) {
    const nuscenes::TrackletFrame& f = tracklet.frames[i];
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

std::string encode_track_entry(const Hash128& key, const std::vector<CachedFrame>& frames) {
  std::string payload;
  append_bytes(payload, static_cast<std::uint32_t>(frames.size()));
  for (const CachedFrame& f : frames) {
    for (int i = 0; i < 3; ++i) append_bytes(payload, f.box.center[i]);
    for (int i = 0; i < 3; ++i) append_bytes(payload, f.box.wlh[i]);
    for (int i = 0; i < 4; ++i) append_bytes(payload, f.box.orientation.coeffs()[i]);
    append_bytes(payload, static_cast<std::int32_t>(f.num_points_with_cues));
  }
  return encode_cache_entry(kMagic, kTrackCacheFormat, key, payload);
}

std::optional<std::vector<CachedFrame>> decode_track_entry(std::string_view bytes, const Hash128& key, std::size_t frames) {
  const std::optional<std::string_view> entry = decode_cache_entry(bytes, kMagic, kTrackCacheFormat, key);
  if (!entry || entry->size() < 4) return std::nullopt;
  const std::string_view payload = *entry;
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

TrackCache::TrackCache(std::string folder) : folder_(std::move(folder)), faults_("track cache " + folder_) {
  if (folder_.empty()) throw InputError("", "--track-cache", "empty track cache folder name");
  if (folder_.size() >= 4096)  // PATH_MAX: no system call would take it
    throw InputError("", "--track-cache", "folder name longer than 4095 bytes: " + quote_for_error(folder_));
  probe_cache_folder(folder_, "track cache");
  (void)program_identity();  // its cost is paid once, before the workers start
}

std::string TrackCache::entry_path(const std::string& tracklet_token, const Hash128& key) const {
  const std::string hex = key.hex();
  return (std::filesystem::path(program_cache_part(folder_)) / hex.substr(0, 2) / (tracklet_token + "-" + hex + ".track")).string();
}

std::optional<std::vector<CachedFrame>> TrackCache::load(const std::string& path, const Hash128& key, std::size_t frames) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
  std::optional<std::vector<CachedFrame>> out;
  try {
    out = decode_track_entry(read_file(path), key, frames);
  } catch (const InputError&) {  // vanished or unreadable: recompute (the store then names any lasting problem)
  }
  if (out)
    ++hits_;
  else
    ++rejected_;
  return out;
}

void TrackCache::store(const std::string& path, const Hash128& key, const std::vector<CachedFrame>& frames) {
  const std::string bytes = encode_track_entry(key, frames);
  {
    const std::lock_guard lock(writers_[key.lo % writers_.size()]);
    try {
      write_file_atomically(path, bytes);
    } catch (const InputError& e) {
      faults_.record(e.what());
      return;
    }
  }
  ++stored_;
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
  return {hits_.load(), stored_.load(), rejected_.load(), uncacheable_.load(), faults_.count()};
}

}  // namespace sot::runner

// The cue cache's payload and its get-or-generate. Entry layout (little-endian; src/cues/README.md):
//   header  the one cache entry header (src/core/cache.hpp), magic "SOTCUES\0"
//   payload u32 masks, u32 cues, u32 foreground points;
//           per mask  i32 camera, i32 mask, f32 score, i32 lidar_points, f64 range_m, i32 cues, u32 label bytes, label,
//                     u32 annotation bytes, annotation
//           per cue   f64 lidar xyz, f64 global xyz, i32 camera, i32 mask, i32 source_point, i32 px, i32 py, f32 depth
//           per point i32 scan_index, i32 camera, i32 mask
// Doubles stay 64-bit so loaded cues are bit-identical to generated ones.
#include "src/cues/cache.hpp"

#include <cstring>

#include "src/core/cache.hpp"
#include "src/core/error.hpp"
#include "src/core/program_identity.hpp"

namespace sot::cues {
namespace {

constexpr CacheMagic kMagic = {'S', 'O', 'T', 'C', 'U', 'E', 'S', '\0'};
constexpr std::size_t kMaskBytes = 4 * 4 + 8 + 4 + 4 + 4;  // without the label and annotation bytes
constexpr std::size_t kCueBytes = 6 * 8 + 5 * 4 + 4;
constexpr std::size_t kForegroundBytes = 3 * 4;
// A field added to these structs must be added to the layout (and kCueCacheFormat bumped).
static_assert(sizeof(Cue) == 72, "Cue changed: update the cache entry layout and kCueCacheFormat");
static_assert(sizeof(MaskSummary) - 2 * sizeof(std::string) == 32, "MaskSummary changed: update the cache entry layout and kCueCacheFormat");
static_assert(sizeof(ForegroundPoint) == 12, "ForegroundPoint changed: update the cache entry layout and kCueCacheFormat");

class Writer {
 public:
  template <class T>
  void put(T v) {
    append_bytes(bytes, v);
  }
  std::string bytes;
};

class Reader {
 public:
  explicit Reader(std::string_view b) : bytes_(b) {}
  template <class T>
  bool get(T& v) {
    if (bytes_.size() - at_ < sizeof(T)) return false;
    std::memcpy(&v, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return true;
  }
  bool get_string(std::size_t n, std::string& s) {
    if (bytes_.size() - at_ < n) return false;
    s.assign(bytes_.data() + at_, n);
    at_ += n;
    return true;
  }
  std::size_t left() const { return bytes_.size() - at_; }

 private:
  std::string_view bytes_;
  std::size_t at_ = 0;
};


std::string encode_payload(const CueSet& set) {
  Writer w;
  w.put(static_cast<std::uint32_t>(set.masks.size()));
  w.put(static_cast<std::uint32_t>(set.cues.size()));
  w.put(static_cast<std::uint32_t>(set.foreground.size()));
  for (const MaskSummary& m : set.masks) {
    w.put<std::int32_t>(m.camera);
    w.put<std::int32_t>(m.mask);
    w.put<float>(m.score);
    w.put<std::int32_t>(m.lidar_points);
    w.put<double>(m.range_m);
    w.put<std::int32_t>(m.cues);
    w.put(static_cast<std::uint32_t>(m.label.size()));
    w.bytes += m.label;
    w.put(static_cast<std::uint32_t>(m.annotation.size()));
    w.bytes += m.annotation;
  }
  for (const Cue& c : set.cues) {
    for (int i = 0; i < 3; ++i) w.put<double>(c.lidar_xyz[i]);
    for (int i = 0; i < 3; ++i) w.put<double>(c.global_xyz[i]);
    w.put<std::int32_t>(c.camera);
    w.put<std::int32_t>(c.mask);
    w.put<std::int32_t>(c.source_point);
    w.put<std::int32_t>(c.px);
    w.put<std::int32_t>(c.py);
    w.put<float>(c.depth);
  }
  for (const ForegroundPoint& p : set.foreground) {
    w.put<std::int32_t>(p.scan_index);
    w.put<std::int32_t>(p.camera);
    w.put<std::int32_t>(p.mask);
  }
  return std::move(w.bytes);
}

std::optional<CueSet> decode_payload(std::string_view payload) {
  Reader r(payload);
  std::uint32_t masks = 0, cues = 0, foreground = 0;
  if (!r.get(masks) || !r.get(cues) || !r.get(foreground)) return std::nullopt;
  // Counts are checked against the bytes left before anything is allocated.
  if (masks > r.left() / kMaskBytes) return std::nullopt;
  CueSet set;
  set.masks.resize(masks);
  for (MaskSummary& m : set.masks) {
    std::uint32_t label = 0, annotation = 0;
    if (!r.get(m.camera) || !r.get(m.mask) || !r.get(m.score) || !r.get(m.lidar_points) || !r.get(m.range_m) || !r.get(m.cues) ||
        !r.get(label) || !r.get_string(label, m.label) || !r.get(annotation) || !r.get_string(annotation, m.annotation))
      return std::nullopt;
  }
  if (cues > r.left() / kCueBytes) return std::nullopt;
  set.cues.resize(cues);
  for (Cue& c : set.cues) {
    for (int i = 0; i < 3; ++i)
      if (!r.get(c.lidar_xyz[i])) return std::nullopt;
    for (int i = 0; i < 3; ++i)
      if (!r.get(c.global_xyz[i])) return std::nullopt;
    if (!r.get(c.camera) || !r.get(c.mask) || !r.get(c.source_point) || !r.get(c.px) || !r.get(c.py) || !r.get(c.depth))
      return std::nullopt;
  }
  if (foreground != r.left() / kForegroundBytes || r.left() % kForegroundBytes != 0) return std::nullopt;
  set.foreground.resize(foreground);
  for (ForegroundPoint& p : set.foreground)
    if (!r.get(p.scan_index) || !r.get(p.camera) || !r.get(p.mask)) return std::nullopt;
  return set;
}

}  // namespace

Hash128 cue_cache_key(const contracts::Frame& frame, const masks::MaskSource& source, const std::vector<masks::OracleBox>& boxes,
                      const CueConfig& config) {
  ContentHash h;
  h.add_string("sotbench cue cache").add_u64(kCueCacheFormat);
  h.add_hash(program_identity());  // a rebuilt program may generate different cues
  h.add_string(to_json(config).dump());  // nlohmann sorts keys: one spelling per configuration
  h.add_hash(masks::mask_fingerprint(frame, source, boxes));
  h.add_hash(contracts::frame_inputs_hash(frame));
  h.add_matrix(frame.sensor_points.xyz);
  return h.digest();
}

Hash128 virtual_points_cache_key(const contracts::Frame& frame, const VirtualPoints& points) {
  ContentHash h;
  h.add_string("sotbench cue cache").add_u64(kCueCacheFormat);
  h.add_hash(program_identity());
  h.add_hash(virtual_points_fingerprint(frame, points));
  h.add_hash(contracts::frame_inputs_hash(frame));
  h.add_matrix(frame.sensor_points.xyz);
  return h.digest();
}

std::string encode_cue_entry(const Hash128& key, const CueSet& cues) {
  return encode_cache_entry(kMagic, kCueCacheFormat, key, encode_payload(cues));
}

std::optional<CueSet> decode_cue_entry(std::string_view bytes, const Hash128& key) {
  const std::optional<std::string_view> payload = decode_cache_entry(bytes, kMagic, kCueCacheFormat, key);
  if (!payload) return std::nullopt;
  return decode_payload(*payload);
}

CueCache::CueCache(std::string folder)
    : store_(std::move(folder), {"cue cache", kMagic, kCueCacheFormat, ".cues", false}) {}

std::string CueCache::entry_path(const contracts::Frame& frame, const Hash128& key) const {
  return store_.entry_path(frame.lidar_token.str(), key);
}

std::optional<CueSet> CueCache::load(const std::string& path, const Hash128& key) {
  const std::optional<std::string> payload = store_.load(path, key);
  if (!payload) return std::nullopt;
  std::optional<CueSet> set = decode_payload(*payload);
  if (!set) store_.reject_loaded();
  return set;
}

void CueCache::store(const std::string& path, const Hash128& key, const CueSet& cues) { (void)store_.store(path, key, encode_payload(cues)); }

CueSet CueCache::get_or_generate(const contracts::Frame& frame, const masks::MaskSource& source, const std::vector<masks::OracleBox>& boxes,
                                 const CueConfig& config) {
  const Hash128 key = cue_cache_key(frame, source, boxes, config);
  const std::string path = entry_path(frame, key);
  if (std::optional<CueSet> hit = load(path, key)) return std::move(*hit);
  CueSet set = generate_cues(frame, masks::load_masks(frame, source, boxes), config);
  store(path, key, set);
  return set;
}

CueSet CueCache::get_or_read(const contracts::Frame& frame, const VirtualPoints& points) {
  const Hash128 key = virtual_points_cache_key(frame, points);
  const std::string path = entry_path(frame, key);
  if (std::optional<CueSet> hit = load(path, key)) return std::move(*hit);
  std::optional<CueSet> set = read_virtual_points(frame, points);
  if (!set) {
    CueSet none;
    none.without_file = true;
    return none;
  }
  store(path, key, *set);
  return std::move(*set);
}

CueCacheStats CueCache::stats() const {
  const EntryStoreStats s = store_.stats();
  return {s.hits, s.stored + s.store_failures, s.rejected, s.store_failures};
}

}  // namespace sot::cues

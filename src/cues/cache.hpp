#pragma once
// The virtual-cue cache: one entry per keyframe and cue configuration in the one keyed entry store
// (src/core/cache.hpp), so later runs skip generation. The key is a 128-bit content hash
// (content_hash.hpp) of everything the cues depend on: the normalised cue configuration JSON, the
// mask source (kind, resolution and the masks' bytes or boxes, mask_fingerprint), the frame's
// inputs (contracts::frame_inputs_hash) and the scan's points; a changed input never reads a stale
// entry. The payload layout is in src/cues/README.md ("Cue cache"). An entry that is truncated,
// corrupt (checksum) or for another key is regenerated and rewritten, never trusted. Thread-safe,
// as the store is.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "src/contracts/frame.hpp"
#include "src/core/cache.hpp"
#include "src/cues/config.hpp"
#include "src/core/content_hash.hpp"
#include "src/cues/generator.hpp"
#include "src/cues/virtual_points.hpp"
#include "src/masks/mask_source.hpp"

namespace sot::cues {

/// Version of the entry layout; bump it when Cue, MaskSummary, ForegroundPoint or the layout
/// change (old entries are then regenerated, not misread).
inline constexpr std::uint32_t kCueCacheFormat = 2;

/// The cache key of one keyframe's cues.
Hash128 cue_cache_key(const contracts::Frame& frame, const masks::MaskSource& source, const std::vector<masks::OracleBox>& boxes,
                      const CueConfig& config);

/// The cache key of one keyframe's cues read from a virtual-point file: the file's content and the
/// source's settings (virtual_points_fingerprint), the frame's inputs and its scan.
Hash128 virtual_points_cache_key(const contracts::Frame& frame, const VirtualPoints& points);

/// A CueSet as an entry file's bytes (header with magic, format, key, payload length and checksum;
/// then the payload), and back. decode returns nothing when the bytes are not a complete, intact
/// entry of `key` (wrong magic, format or key, truncated, checksum mismatch, inconsistent counts).
std::string encode_cue_entry(const Hash128& key, const CueSet& cues);
std::optional<CueSet> decode_cue_entry(std::string_view bytes, const Hash128& key);

struct CueCacheStats {
  std::size_t hits = 0;       ///< entries read
  std::size_t generated = 0;  ///< cue sets generated and stored (missing entries)
  std::size_t rejected = 0;   ///< entries found truncated or corrupt, regenerated (counted in generated too)
  std::size_t store_failures = 0;  ///< generated cue sets that could not be stored (a full or read-only disk)
};

class CueCache {
 public:
  /// The cache folder, created and probed now (sot::EntryStore): InputError when `folder` is empty,
  /// is not a folder, or cannot be created or written.
  explicit CueCache(std::string folder);

  /// The keyframe's cues from its entry, or generated (load_masks + generate_cues) and stored.
  /// Errors of the inputs (mask files, ...) are load_masks' InputErrors; an entry that cannot be
  /// written is a miss (CacheWriteFaults: counted, the first one warned about), never an error.
  CueSet get_or_generate(const contracts::Frame& frame, const masks::MaskSource& source, const std::vector<masks::OracleBox>& boxes,
                         const CueConfig& config);

  /// The keyframe's cues read from its virtual-point file (read_virtual_points), from the entry when
  /// the file's content is the same. A missing file of a source that allows it gives a set with
  /// `without_file`, never stored.
  CueSet get_or_read(const contracts::Frame& frame, const VirtualPoints& points);

  /// The entry file of a key: <folder>/<program identity>/<lidar token>-<key hex>.cues
  /// (sot::program_cache_part).
  std::string entry_path(const contracts::Frame& frame, const Hash128& key) const;
  /// The entry's cues; nothing when the file is missing or not an intact entry of `key`.
  std::optional<CueSet> load(const std::string& path, const Hash128& key);
  /// Writes the entry atomically; a write that fails is counted (stats().store_failures).
  void store(const std::string& path, const Hash128& key, const CueSet& cues);

  const std::string& folder() const { return store_.folder(); }
  CueCacheStats stats() const;

 private:
  EntryStore store_;
};

}  // namespace sot::cues

#pragma once
// The virtual-cue cache: one file per keyframe and cue configuration, so later runs skip
// generation. The key is a 128-bit content hash (content_hash.hpp) of everything the cues depend
// on: the normalised cue configuration JSON, the mask source (kind, resolution and the masks'
// bytes or boxes, mask_fingerprint), the scan's points, the lidar and camera geometry and the
// LiDAR sample_data token; a changed input never reads a stale entry. The file layout is in
// src/cues/README.md ("Cue cache"). An entry that is truncated, corrupt (checksum) or for another
// key is regenerated and rewritten, never trusted. Thread-safe: any number of TBB tasks may call
// get_or_generate at once, on the same key too (entries are written atomically, one writer per
// key at a time in this process; other processes write through their own temporary files).
#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "src/contracts/frame.hpp"
#include "src/core/cache.hpp"
#include "src/cues/config.hpp"
#include "src/core/content_hash.hpp"
#include "src/cues/generator.hpp"
#include "src/masks/mask_source.hpp"

namespace sot::cues {

/// Version of the entry layout; bump it when Cue, MaskSummary, ForegroundPoint or the layout
/// change (old entries are then regenerated, not misread).
inline constexpr std::uint32_t kCueCacheFormat = 2;

/// The cache key of one keyframe's cues.
Hash128 cue_cache_key(const contracts::Frame& frame, const masks::MaskSource& source, const std::vector<masks::OracleBox>& boxes,
                      const CueConfig& config);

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
  /// The cache folder, created and probed now (sot::probe_cache_folder): InputError when
  /// `folder` is empty, is not a folder, or cannot be created or written.
  explicit CueCache(std::string folder);

  /// The keyframe's cues from its entry, or generated (load_masks + generate_cues) and stored.
  /// Errors of the inputs (mask files, ...) are load_masks' InputErrors; an entry that cannot be
  /// written is a miss (CacheWriteFaults: counted, the first one warned about), never an error.
  CueSet get_or_generate(const contracts::Frame& frame, const masks::MaskSource& source, const std::vector<masks::OracleBox>& boxes,
                         const CueConfig& config);

  /// The entry file of a key: <folder>/<program identity>/<lidar token>-<key hex>.cues
  /// (sot::program_cache_part).
  std::string entry_path(const contracts::Frame& frame, const Hash128& key) const;
  /// The entry's cues; nothing when the file is missing or not an intact entry of `key`
  /// (`rejected` then tells which).
  std::optional<CueSet> load(const std::string& path, const Hash128& key, bool* rejected = nullptr) const;
  /// Writes the entry atomically; a write that fails is counted (stats().store_failures).
  void store(const std::string& path, const Hash128& key, const CueSet& cues);

  const std::string& folder() const { return folder_; }
  CueCacheStats stats() const;

 private:
  std::string folder_;
  std::array<std::mutex, 64> writers_;  ///< one writer per key stripe (atomic writes share a temporary name per process)
  std::atomic<std::size_t> hits_{0}, generated_{0}, rejected_{0};
  CacheWriteFaults faults_;
};

/// The one way to a keyframe's cues, for every command, the runner and training: read back from
/// `cache` (may be null: none) or generated from the source's masks (load_masks + generate_cues);
/// both give bit-identical CueSets. Errors are load_masks' InputErrors.
CueSet cues_for(const contracts::Frame& frame, const masks::MaskSource& source, const std::vector<masks::OracleBox>& boxes, const CueConfig& config,
                CueCache* cache = nullptr);

}  // namespace sot::cues

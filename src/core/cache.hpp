#pragma once
// The one cache module: the keyed entry store that the two caches (the cue cache,
// src/cues/cache.hpp, and the track cache, src/runner/track_cache.hpp) are built on, and what
// `sotbench cache` reads of their folders. Their keys are content hashes
// (src/core/content_hash.hpp) that include the program's identity (src/core/program_identity.hpp);
// an entry file is one header and a payload, written atomically (src/core/atomic_file.hpp); the
// folder is probed before any work, and a write that fails during a run is a miss, counted, with
// one warning line, never a failure of the tracklet or an abort of the run (the result is the
// same, only slower the next time). A program writes its entries into its own part of the folder,
// named by its identity, so the entries no other run of it can read (another build's, the Python
// module's) are found and removed whole (`sotbench cache --prune`).
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

#include "src/core/content_hash.hpp"

namespace sot {

/// The header of every cache entry file, little-endian:
///   char[8] magic, u32 format, u64 key.lo, u64 key.hi, u64 payload bytes, u64 payload checksum
/// (the low word of the payload's ContentHash), then the payload.
inline constexpr std::size_t kCacheEntryHeaderBytes = 8 + 4 + 8 + 8 + 8 + 8;
using CacheMagic = std::array<char, 8>;

/// A value's bytes appended to an entry or payload being written, and read back at `at` (which
/// moves on; the caller has checked the length), in the machine's order, which is little-endian on
/// every machine sotbench builds for (static_assert in cache.cpp).
template <class T>
void append_bytes(std::string& out, T v) {
  static_assert(std::is_arithmetic_v<T>);
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}
template <class T>
T read_bytes(std::string_view bytes, std::size_t& at) {
  static_assert(std::is_arithmetic_v<T>);
  T v{};
  std::memcpy(&v, bytes.data() + at, sizeof(T));
  at += sizeof(T);
  return v;
}

/// The entry file's bytes: the header, then `payload`.
std::string encode_cache_entry(const CacheMagic& magic, std::uint32_t format, const Hash128& key, std::string_view payload);
/// The payload of an entry file (a view into `bytes`), or nullopt when the file is not such an
/// entry: another magic, format or key, a length that does not match, a payload whose checksum does
/// not (a truncated or corrupt file is a miss, never an error).
std::optional<std::string_view> decode_cache_entry(std::string_view bytes, const CacheMagic& magic, std::uint32_t format,
                                                   const Hash128& key);

/// Creates `folder` and writes and removes a probe file in it. InputError naming the folder and
/// the system's reason when it is not a folder, cannot be created or cannot be written (a
/// read-only file system, no permission). `what` names the cache in messages ("cue cache").
void probe_cache_folder(const std::string& folder, std::string_view what);

/// This program's part of a cache folder: <folder>/<program identity, 32 hex digits>.
std::string program_cache_part(const std::string& folder);

/// The entry files of a cache folder (*.cues, *.track at any depth, and the temporary files of
/// such entries that a killed run left): this program's (below program_cache_part) and the others'.
struct CacheUse {
  std::size_t entries = 0, other_entries = 0;
  std::uintmax_t bytes = 0, other_bytes = 0;
};
/// What `folder` holds. InputError naming it when it is missing, not a folder or unreadable.
CacheUse cache_use(const std::string& folder);
/// Removes the entry files outside this program's part, and the folders that leaves empty
/// (nothing else: a file a user put there stays). Returns what was removed (in other_*), and what
/// is kept (entries, bytes). InputError as cache_use, or naming a file that cannot be removed.
CacheUse prune_cache(const std::string& folder);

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

/// What an EntryStore did so far.
struct EntryStoreStats {
  std::size_t hits = 0;            ///< intact entries read
  std::size_t rejected = 0;        ///< entries found but unreadable, truncated, corrupt or of another key
  std::size_t stored = 0;          ///< entries written
  std::size_t store_failures = 0;  ///< entries that could not be written (a full or read-only disk)
};

/// The one keyed entry store: payloads under 128-bit content keys, one file each in this program's
/// part of a folder (program_cache_part), as the entry header above and written atomically.
/// Thread-safe: any number of workers may load and store at once, on the same key too (one writer
/// per key stripe in this process, since atomic writes share a temporary name per process; other
/// processes write through their own temporary files). A load that finds no intact entry of its
/// key is a miss; a store that fails is counted (CacheWriteFaults), never an error.
class EntryStore {
 public:
  struct Kind {
    std::string what;          ///< names the cache in messages: "cue cache"
    CacheMagic magic;
    std::uint32_t format;      ///< the entry layout's version
    std::string extension;     ///< of the entry files: ".cues"
    bool fan_out = false;      ///< entries in subfolders named by the key's first two hex digits
  };
  /// Creates and probes the folder now (probe_cache_folder). InputError naming no option (the
  /// command that catches it adds its own): an empty name, a name longer than PATH_MAX, a file, a
  /// folder that cannot be created or written.
  EntryStore(std::string folder, Kind kind);

  /// The entry file of a key: <part>/[<2 hex>/]<name>-<key hex><extension>; `name` makes the file
  /// findable by a reader (a token).
  std::string entry_path(std::string_view name, const Hash128& key) const;
  /// The payload of the entry at `path`, counted as a hit, or nothing: a miss, counted as rejected
  /// when a file was there but is not an intact entry of `key`.
  std::optional<std::string> load(const std::string& path, const Hash128& key);
  /// Counts a payload that load returned but the cache could not decode: rejected, not a hit.
  void reject_loaded();
  /// Writes the entry; returns false (counted, the first failure warned about) when it cannot.
  bool store(const std::string& path, const Hash128& key, std::string_view payload);

  const std::string& folder() const { return folder_; }
  EntryStoreStats stats() const;

 private:
  std::string folder_;
  Kind kind_;
  std::array<std::mutex, 64> writers_;
  std::atomic<std::size_t> hits_{0}, rejected_{0}, stored_{0};
  CacheWriteFaults faults_;
};

}  // namespace sot

#include "src/core/cache.hpp"

#include <unistd.h>

#include <bit>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <vector>

#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/program_identity.hpp"

namespace sot {

namespace {

static_assert(std::endian::native == std::endian::little, "cache entries are written in the machine's (little-endian) order");

std::uint64_t checksum(std::string_view payload) { return ContentHash().add_bytes(payload).digest().lo; }

}  // namespace

std::string encode_cache_entry(const CacheMagic& magic, std::uint32_t format, const Hash128& key, std::string_view payload) {
  std::string out(magic.data(), magic.size());
  out.reserve(kCacheEntryHeaderBytes + payload.size());
  append_bytes(out, format);
  append_bytes(out, key.lo);
  append_bytes(out, key.hi);
  append_bytes(out, static_cast<std::uint64_t>(payload.size()));
  append_bytes(out, checksum(payload));
  out.append(payload);
  return out;
}

std::optional<std::string_view> decode_cache_entry(std::string_view bytes, const CacheMagic& magic, std::uint32_t format,
                                                   const Hash128& key) {
  if (bytes.size() < kCacheEntryHeaderBytes || std::memcmp(bytes.data(), magic.data(), magic.size()) != 0) return std::nullopt;
  std::size_t at = magic.size();
  const auto stored_format = read_bytes<std::uint32_t>(bytes, at);
  Hash128 stored;
  stored.lo = read_bytes<std::uint64_t>(bytes, at);
  stored.hi = read_bytes<std::uint64_t>(bytes, at);
  const auto length = read_bytes<std::uint64_t>(bytes, at);
  const auto sum = read_bytes<std::uint64_t>(bytes, at);
  if (stored_format != format || stored != key || length != bytes.size() - kCacheEntryHeaderBytes) return std::nullopt;
  const std::string_view payload = bytes.substr(kCacheEntryHeaderBytes);
  if (checksum(payload) != sum) return std::nullopt;
  return payload;
}

void probe_cache_folder(const std::string& folder, std::string_view what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(folder, ec) && !fs::is_directory(folder, ec)) throw InputError(folder, "", "the " + std::string(what) + " must be a folder");
  fs::create_directories(folder, ec);
  if (ec) throw InputError(folder, "", "cannot create the " + std::string(what) + " folder: " + ec.message());
  // Writable now, not after the first tracklet: a probe written atomically and removed.
  const std::string probe = (fs::path(folder) / (".probe-" + std::to_string(::getpid()))).string();
  try {
    write_file_atomically(probe, "");
  } catch (const InputError& e) {
    throw InputError(folder, "", "the " + std::string(what) + " folder cannot be written (" + e.what() + ")");
  }
  fs::remove(probe, ec);
}

std::string program_cache_part(const std::string& folder) {
  return (std::filesystem::path(folder) / program_identity().hex()).string();
}

namespace {

/// An entry (*.cues, *.track) or the temporary file of one that a killed run left (*.cues.tmp.PID).
bool is_entry_file(const std::filesystem::directory_entry& e) {
  std::error_code ec;
  if (!e.is_regular_file(ec)) return false;
  const std::string name = e.path().filename().string();
  for (const std::string_view ext : {".cues", ".track"}) {
    if (name.size() > ext.size() && name.compare(name.size() - ext.size(), ext.size(), ext) == 0) return true;
    if (name.find(std::string(ext) + ".tmp.") != std::string::npos) return true;
  }
  return false;
}

/// Every entry file of `folder` with whether it is in this program's part; `remove` deletes the
/// others (and then the folders left empty, deepest first).
CacheUse walk_cache(const std::string& folder, bool remove) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(folder, ec)) throw InputError(folder, "", "no such cache folder");
  if (!fs::is_directory(folder, ec)) throw InputError(folder, "", "not a folder (a cache is a folder)");
  const std::string part = program_identity().hex();
  CacheUse use;
  std::vector<fs::path> folders;
  bool mine = false;      // below the top level, the top-level folder's name decides
  std::error_code walk;  // the iteration's own error (a subfolder that cannot be read)
  fs::recursive_directory_iterator it(folder, fs::directory_options::none, walk);
  for (const fs::recursive_directory_iterator end; !walk && it != end; it.increment(walk)) {
    const fs::directory_entry& e = *it;
    if (it.depth() == 0) mine = e.path().filename() == part;
    if (e.is_symlink(ec)) continue;  // a link is never followed (the iterator does not) nor removed
    if (e.is_directory(ec)) {
      if (!mine) folders.push_back(e.path());
      continue;
    }
    if (!is_entry_file(e)) continue;
    const std::uintmax_t size = e.file_size(ec);
    if (mine) {
      ++use.entries;
      use.bytes += size;
      continue;
    }
    ++use.other_entries;
    use.other_bytes += size;
    if (remove && !fs::remove(e.path(), ec) && ec)
      throw InputError(e.path().string(), "", "cannot remove the cache entry: " + ec.message());
  }
  if (walk) throw InputError(folder, "", "cannot read the cache folder: " + walk.message());
  if (remove) {
    for (auto f = folders.rbegin(); f != folders.rend(); ++f) {
      if (fs::is_empty(*f, ec)) fs::remove(*f, ec);  // one that is not empty holds a user's file: kept
    }
  }
  return use;
}

}  // namespace

CacheUse cache_use(const std::string& folder) { return walk_cache(folder, false); }
CacheUse prune_cache(const std::string& folder) { return walk_cache(folder, true); }

void CacheWriteFaults::record(const std::string& reason) noexcept {
  if (count_++ > 0) return;
  try {
    std::cerr << "sotbench: warning: " << what_ << ": an entry could not be stored (" << reason
              << "); the run goes on without it, and later such failures are counted, not printed\n";
  } catch (...) {  // a warning never ends the run
  }
}

EntryStore::EntryStore(std::string folder, Kind kind)
    : folder_(std::move(folder)), kind_(std::move(kind)), faults_(kind_.what + " " + folder_) {
  if (folder_.empty()) throw InputError("", "", "empty " + kind_.what + " folder name");
  if (folder_.size() >= 4096)  // PATH_MAX: no system call would take it
    throw InputError("", "", kind_.what + " folder name longer than 4095 bytes: " + quote_for_error(folder_));
  probe_cache_folder(folder_, kind_.what);
  (void)program_identity();  // its cost is paid once, before the workers start
}

std::string EntryStore::entry_path(std::string_view name, const Hash128& key) const {
  const std::string hex = key.hex();
  std::filesystem::path p(program_cache_part(folder_));
  if (kind_.fan_out) p /= hex.substr(0, 2);
  return (p / (std::string(name) + "-" + hex + kind_.extension)).string();
}

std::optional<std::string> EntryStore::load(const std::string& path, const Hash128& key) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
  std::optional<std::string> payload;
  try {
    const std::string bytes = read_file(path);
    if (const auto p = decode_cache_entry(bytes, kind_.magic, kind_.format, key)) payload.emplace(*p);
  } catch (const InputError&) {  // vanished or unreadable: computed again (the store then names any lasting problem)
  }
  if (payload)
    ++hits_;
  else
    ++rejected_;
  return payload;
}

void EntryStore::reject_loaded() {
  --hits_;
  ++rejected_;
}

bool EntryStore::store(const std::string& path, const Hash128& key, std::string_view payload) {
  const std::string bytes = encode_cache_entry(kind_.magic, kind_.format, key, payload);
  const std::lock_guard lock(writers_[key.lo % writers_.size()]);
  try {
    write_file_atomically(path, bytes);
  } catch (const InputError& e) {
    faults_.record(e.what());
    return false;
  }
  ++stored_;
  return true;
}

EntryStoreStats EntryStore::stats() const { return {hits_.load(), rejected_.load(), stored_.load(), faults_.count()}; }

}  // namespace sot

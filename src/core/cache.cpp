#include "src/core/cache.hpp"

#include <unistd.h>

#include <bit>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"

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

void CacheWriteFaults::record(const std::string& reason) noexcept {
  if (count_++ > 0) return;
  try {
    std::cerr << "sotbench: warning: " << what_ << ": an entry could not be stored (" << reason
              << "); the run goes on without it, and later such failures are counted, not printed\n";
  } catch (...) {  // a warning never ends the run
  }
}

}  // namespace sot

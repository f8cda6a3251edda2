#include "src/core/zip_checksums.hpp"

#include <zlib.h>

#include <cstdint>
#include <algorithm>
#include <limits>
#include <optional>

#include "src/core/error.hpp"
#include "src/core/error_text.hpp"

namespace sot {
namespace {

/// Little-endian fields of an archive, every read bounds-checked.
class Reader {
 public:
  Reader(std::string_view bytes, const std::string& file) : b_(bytes), file_(file) {}
  std::uint64_t at(std::uint64_t offset, int width) const {
    if (offset > b_.size() || static_cast<std::uint64_t>(width) > b_.size() - offset) fail("", "truncated (a field past the end of the file)");
    std::uint64_t v = 0;
    for (int i = width - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b_[offset + static_cast<std::uint64_t>(i)]);
    return v;
  }
  std::string_view span(std::uint64_t offset, std::uint64_t size, const std::string& entry) const {
    if (offset > b_.size() || size > b_.size() - offset) fail(entry, "truncated (its data runs past the end of the file)");
    return b_.substr(offset, size);
  }
  [[noreturn]] void fail(const std::string& entry, const std::string& what) const {
    throw InputError(file_, entry.empty() ? "" : "entry " + quote_for_error(entry), "damaged archive: " + what);
  }
  std::uint64_t size() const { return b_.size(); }

 private:
  std::string_view b_;
  const std::string& file_;
};

constexpr std::uint32_t kEndOfDirectory = 0x06054b50, kEnd64Locator = 0x07064b50, kEnd64 = 0x06064b50,
                        kDirectoryEntry = 0x02014b50, kLocalHeader = 0x04034b50;

}  // namespace

unsigned crc32(std::string_view bytes) {
  uLong c = ::crc32(0L, Z_NULL, 0);
  for (std::size_t done = 0; done < bytes.size();) {  // zlib takes at most 4 GiB at a time
    const auto n = static_cast<uInt>(std::min<std::size_t>(bytes.size() - done, std::numeric_limits<uInt>::max()));
    c = ::crc32(c, reinterpret_cast<const Bytef*>(bytes.data() + done), n);
    done += n;
  }
  return static_cast<unsigned>(c);
}

namespace {

/// The CRC-32 of a raw-deflated entry's `size` bytes once inflated ("" when they do not inflate to
/// exactly that many bytes).
std::optional<unsigned> crc32_of_deflated(std::string_view in, std::uint64_t size) {
  z_stream z{};
  if (inflateInit2(&z, -MAX_WBITS) != Z_OK) return std::nullopt;
  std::string block(1 << 16, '\0');
  uLong c = ::crc32(0L, Z_NULL, 0);
  std::uint64_t out = 0;
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = static_cast<uInt>(std::min<std::size_t>(in.size(), std::numeric_limits<uInt>::max()));
  int rc = Z_OK;
  while (rc == Z_OK) {
    z.next_out = reinterpret_cast<Bytef*>(block.data());
    z.avail_out = static_cast<uInt>(block.size());
    rc = inflate(&z, Z_NO_FLUSH);
    const std::size_t got = block.size() - z.avail_out;
    c = ::crc32(c, reinterpret_cast<const Bytef*>(block.data()), static_cast<uInt>(got));
    out += got;
    if (rc == Z_OK && got == 0 && z.avail_in == 0) rc = Z_BUF_ERROR;  // input ended before the stream did
  }
  inflateEnd(&z);
  if (rc != Z_STREAM_END || out != size) return std::nullopt;
  return static_cast<unsigned>(c);
}

}  // namespace

void verify_zip_checksums(std::string_view bytes, const std::string& file) {
  const Reader r(bytes, file);
  // The end-of-central-directory record: the last signature within the final 22 + 65535 bytes.
  if (r.size() < 22) r.fail("", "too short for a zip archive");
  std::uint64_t end = r.size() - 22;
  const std::uint64_t lowest = r.size() > 22 + 65535 ? r.size() - 22 - 65535 : 0;
  while (r.at(end, 4) != kEndOfDirectory) {
    if (end == lowest) r.fail("", "no end of central directory (truncated?)");
    --end;
  }
  std::uint64_t entries = r.at(end + 10, 2), directory = r.at(end + 16, 4);
  if (entries == 0xFFFF || directory == 0xFFFFFFFF) {  // zip64: the locator sits just before
    if (end < 20 || r.at(end - 20, 4) != kEnd64Locator) r.fail("", "zip64 locator missing");
    const std::uint64_t end64 = r.at(end - 20 + 8, 8);
    if (r.at(end64, 4) != kEnd64) r.fail("", "zip64 end of central directory missing");
    entries = r.at(end64 + 32, 8);
    directory = r.at(end64 + 48, 8);
  }
  if (entries == 0) r.fail("", "holds no entries");
  std::uint64_t at = directory;
  for (std::uint64_t i = 0; i < entries; ++i) {
    if (r.at(at, 4) != kDirectoryEntry) r.fail("", "central directory entry " + std::to_string(i) + " is damaged");
    const std::uint64_t method = r.at(at + 10, 2), crc = r.at(at + 16, 4), name_len = r.at(at + 28, 2),
                        extra_len = r.at(at + 30, 2), comment_len = r.at(at + 32, 2);
    std::uint64_t stored_size = r.at(at + 20, 4), size = r.at(at + 24, 4), local = r.at(at + 42, 4);
    const std::string name(r.span(at + 46, name_len, ""));
    // Sizes and offset too large for 32 bits are in the zip64 extra field (id 1), in this order:
    // uncompressed size, compressed size, local header offset.
    for (std::uint64_t x = at + 46 + name_len; x + 4 <= at + 46 + name_len + extra_len;) {
      const std::uint64_t id = r.at(x, 2), len = r.at(x + 2, 2);
      if (id == 1) {
        std::uint64_t f = x + 4;
        if (size == 0xFFFFFFFF) size = r.at(f, 8), f += 8;
        if (stored_size == 0xFFFFFFFF) stored_size = r.at(f, 8), f += 8;
        if (local == 0xFFFFFFFF) local = r.at(f, 8);
      }
      x += 4 + len;
    }
    if (r.at(local, 4) != kLocalHeader) r.fail(name, "its local header is missing");
    const std::uint64_t data = local + 30 + r.at(local + 26, 2) + r.at(local + 28, 2);
    const std::string_view stored = r.span(data, stored_size, name);
    std::optional<unsigned> actual;
    if (method == 0) {
      if (size != stored_size) r.fail(name, "stored entry whose two sizes differ");
      actual = crc32(stored);
    } else if (method == 8) {
      actual = crc32_of_deflated(stored, size);
      if (!actual) r.fail(name, "its compressed data does not inflate to its recorded size");
    } else {
      r.fail(name, "compressed with method " + std::to_string(method) + " (zip archives of torch use 0 and 8)");
    }
    if (*actual != crc) r.fail(name, "its CRC-32 differs from the recorded one (the file was changed or damaged)");
    at += 46 + name_len + extra_len + comment_len;
  }
}

}  // namespace sot

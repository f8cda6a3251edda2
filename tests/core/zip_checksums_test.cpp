// The zip integrity check of torch files on archives built here byte by byte: a sound archive
// passes (stored and deflated), a changed data byte, a cut file, an unknown method and a damaged directory are each one
// error naming the file and the entry. (A real torch file: tests/training/training_test.cpp.)
#include <gtest/gtest.h>
#include <zlib.h>

#include <string>
#include <utility>
#include <vector>

#include "src/core/error.hpp"
#include "src/core/zip_checksums.hpp"
#include "tests/support/input_error.hpp"

namespace {

void put(std::string& out, std::uint64_t v, int width) {
  for (int i = 0; i < width; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

/// Raw deflate (zip's method 8) of the bytes.
std::string deflated(const std::string& in) {
  z_stream z{};
  EXPECT_EQ(deflateInit2(&z, 6, Z_DEFLATED, -MAX_WBITS, 8, Z_DEFAULT_STRATEGY), Z_OK);
  std::string out(deflateBound(&z, static_cast<uLong>(in.size())), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = static_cast<uInt>(in.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

/// A zip archive of the entries, stored (method 0, torch's tensors) or deflated (8, its code);
/// `raw_method` writes the data as given under another method number.
std::string zip_of(const std::vector<std::pair<std::string, std::string>>& entries, int method = 0, int raw_method = -1) {
  std::string out, directory;
  for (const auto& [name, plain] : entries) {
    const std::uint64_t local = out.size();
    const unsigned crc = sot::crc32(plain);
    const std::string data = method == 8 ? deflated(plain) : plain;
    if (raw_method >= 0) method = raw_method;
    put(out, 0x04034b50, 4);
    put(out, 20, 2), put(out, 0, 2), put(out, static_cast<std::uint64_t>(method), 2), put(out, 0, 2), put(out, 0, 2);
    put(out, crc, 4), put(out, data.size(), 4), put(out, plain.size(), 4), put(out, name.size(), 2), put(out, 0, 2);
    out += name + data;
    put(directory, 0x02014b50, 4);
    put(directory, 20, 2), put(directory, 20, 2), put(directory, 0, 2), put(directory, static_cast<std::uint64_t>(method), 2);
    put(directory, 0, 2), put(directory, 0, 2), put(directory, crc, 4), put(directory, data.size(), 4), put(directory, plain.size(), 4);
    put(directory, name.size(), 2), put(directory, 0, 2), put(directory, 0, 2), put(directory, 0, 2), put(directory, 0, 2);
    put(directory, 0, 4), put(directory, local, 4);
    directory += name;
  }
  const std::uint64_t at = out.size();
  out += directory;
  put(out, 0x06054b50, 4);
  put(out, 0, 2), put(out, 0, 2), put(out, entries.size(), 2), put(out, entries.size(), 2);
  put(out, directory.size(), 4), put(out, at, 4), put(out, 0, 2);
  return out;
}

std::string error_of(const std::string& bytes) {
  return sot::testing::input_error_of([&] { sot::verify_zip_checksums(bytes, "w.pt"); });
}

const std::vector<std::pair<std::string, std::string>> kEntries = {{"archive/data.pkl", "pickle bytes"},
                                                                   {"archive/data/0", std::string(4000, '\x3f')}};

TEST(ZipChecksums, Crc32OfTheStandardCheckString) { EXPECT_EQ(sot::crc32("123456789"), 0xCBF43926u); }

TEST(ZipChecksums, SoundArchivesPass) {
  EXPECT_EQ(error_of(zip_of(kEntries)), "(no error)");
  EXPECT_EQ(error_of(zip_of(kEntries, 8)), "(no error)");
}

TEST(ZipChecksums, AChangedDeflatedByteIsFound) {
  std::string bytes = zip_of({{"archive/code.py", std::string(3000, 'x') + "def forward(self): return 1\n"}}, 8);
  bytes[50] = static_cast<char>(bytes[50] ^ 0x04);  // inside the deflated data (from byte 45)
  EXPECT_NE(error_of(bytes).find("entry \"archive/code.py\": damaged archive: its"), std::string::npos) << error_of(bytes);
}

TEST(ZipChecksums, AChangedDataByteNamesItsEntry) {
  std::string bytes = zip_of(kEntries);
  bytes[bytes.find(std::string(100, '\x3f')) + 1234] = '\x40';
  EXPECT_EQ(error_of(bytes),
            "w.pt: entry \"archive/data/0\": damaged archive: its CRC-32 differs from the recorded one (the file was changed or damaged)");
}

TEST(ZipChecksums, CutShortCompressedOrNoDirectoryAreErrors) {
  const std::string bytes = zip_of(kEntries);
  EXPECT_NE(error_of(bytes.substr(0, bytes.size() / 2)).find("no end of central directory"), std::string::npos);
  EXPECT_NE(error_of("").find("too short"), std::string::npos);
  EXPECT_NE(error_of(zip_of(kEntries, 0, 8)).find("entry \"archive/data.pkl\": damaged archive: its compressed data does not inflate"),
            std::string::npos);
  EXPECT_NE(error_of(zip_of(kEntries, 0, 12)).find("compressed with method 12"), std::string::npos);
  std::string moved = bytes;  // the directory offset pointing into the data
  moved[moved.size() - 6] = 1;
  EXPECT_NE(error_of(moved).find("central directory entry 0 is damaged"), std::string::npos) << error_of(moved);
  EXPECT_NE(error_of(zip_of({})).find("holds no entries"), std::string::npos);
}

}  // namespace

#pragma once
// The integrity check of a zip archive's entries, for the files torch writes (weights and training
// checkpoints are zip archives, tensors stored and code deflated, each entry with a CRC-32 that
// libtorch's reader does not compare): a byte changed in an entry is found before the archive is used.
#include <string>
#include <string_view>

namespace sot {

/// Checks every entry of the zip archive in `bytes` (zip64 too): its local header where the
/// central directory says, and the CRC-32 of its data (inflated, for a deflated entry) equal to the
/// recorded one. Throws InputError naming `file` and the entry for a damaged or truncated archive,
/// an entry compressed otherwise than deflate, or a checksum that differs.
void verify_zip_checksums(std::string_view bytes, const std::string& file);

/// The CRC-32 of zip, PNG and gzip (zlib's).
unsigned crc32(std::string_view bytes);

}  // namespace sot

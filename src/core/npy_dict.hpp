#pragma once
// A safe reader of what `np.save(path, d)` writes for a Python dict d (numpy wraps d in a 0-d
// object array and pickles it), e.g. the MVP / MVCTrack releases' virtual-point files
// `samples/LIDAR_TOP_VIRTUAL/<scan>.pcd.bin.pkl.npy`. The pickle is interpreted, never executed: a
// small stack machine knows only the opcodes and the numpy globals this format needs and builds
// plain values from them. Any other opcode or global, and any input past the bounds below, is one
// InputError naming the file, the byte and the reason (src/cues/README.md, "Reading np.save'd dicts").
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace sot::npy {

/// Files larger than this (1 GiB) are refused before any byte is read. A real MVP file is a few
/// MB (30k virtual points x 14 float32 = 1.7 MB); the reader holds the file and its values (as
/// doubles, twice a float32 file) in memory, so the bound keeps a hostile file near 3 GiB.
inline constexpr std::uint64_t kMaxFileBytes = std::uint64_t{1} << 30;
/// A .npy header (the Python dict literal) longer than this is refused: numpy's own default
/// (np.lib.format's max_header_size); np.save writes 118 bytes for a dict.
inline constexpr std::size_t kMaxHeaderBytes = 10000;
/// Containers (dict, list, tuple) nested deeper than this, counting the file's dict as 1, are
/// refused; the releases' dict holds arrays only (depth 1).
inline constexpr int kMaxNesting = 16;
/// Objects a pickle may create, stack entries and memo entries, at most (each): a real file has
/// about a hundred; a bound keeps a file of a billion one-byte opcodes from taking its size in
/// bookkeeping.
inline constexpr std::size_t kMaxObjects = std::size_t{1} << 20;

/// One numeric array of the file.
struct Array {
  std::vector<std::int64_t> shape;  ///< numpy's shape (empty for a 0-d array)
  char kind = 'f';                  ///< 'f' float, 'i' signed int, 'u' unsigned int, 'b' bool
  int item_bytes = 4;               ///< the dtype's item size (4 for float32, 8 for float64 / int64, ...)
  std::vector<double> values;       ///< every element in C (row-major) order, whatever the file's order; exact
                                    ///< (float32/float64 exactly; an integer beyond 2^53 in magnitude is an InputError)
  std::size_t size() const;         ///< product of shape (1 for 0-d)
};

/// The dict of an np.save'd file.
struct Dict {
  std::map<std::string, Array> arrays;  ///< keys whose value is a numeric ndarray
  std::vector<std::string> other_keys;  ///< keys with other plain values (None, bool, int, float, str, bytes, numpy
                                        ///< scalars, and lists / tuples / dicts of those within kMaxNesting), by name
                                        ///< only, sorted
};

/// Parses the bytes of a file; every problem is one InputError(file, where, reason), where is
/// "npy header", "byte N (OPCODE)" (N counted from the file's start) or "key 'name'".
Dict parse_npy_dict(std::string_view bytes, const std::string& file);

/// Reads and parses a file: missing, a directory, unreadable, empty or larger than kMaxFileBytes is
/// an InputError naming it.
Dict read_npy_dict(const std::string& path);

}  // namespace sot::npy

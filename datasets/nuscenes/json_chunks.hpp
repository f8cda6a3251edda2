#pragma once
// Splits a table file (one JSON array of objects) into chunks of whole records without parsing
// it: a small scanner tracks strings, escapes and bracket nesting, so a multi-GB table is read
// a few MB at a time and each chunk can be parsed on its own (by simdjson, in parallel).
//
// A chunk's text is `[` record `,` ... record `]`: the bytes of the file between its first and
// last record, wrapped so that it is itself a JSON array, followed by simdjson's padding.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "src/core/error.hpp"

namespace sot::nuscenes::json {

/// Bytes kept readable after every chunk's text (simdjson's SIMDJSON_PADDING is 64).
inline constexpr std::size_t kChunkPadding = 64;

struct RecordChunk {
  std::unique_ptr<char[]> data;  ///< the chunk's bytes; text is data[begin, end), then padding
  std::size_t capacity = 0;      ///< allocated bytes of data
  std::size_t begin = 0, end = 0;
  std::vector<std::size_t> record_begin;  ///< offsets in data of each record's '{'
  std::vector<std::size_t> record_end;    ///< offsets in data just past each record's '}'
  std::int64_t first_record = 0;          ///< table index of the chunk's first record
  std::uint64_t file_offset = 0;          ///< file offset of data[0]
  /// A structural error met right after this chunk's records (reported after them, in order).
  std::optional<InputError> trailing_error;

  std::size_t count() const { return record_begin.size(); }
  std::string_view text() const { return {data.get() + begin, end - begin}; }
  std::string_view record(std::size_t k) const {
    return {data.get() + record_begin[k], record_end[k] - record_begin[k]};
  }
};

/// Reads a table file chunk by chunk. Construction throws InputError if the file cannot be
/// opened (ENOENT: "table file not found"). Structural errors (not an array, bad nesting,
/// truncation, content after the end) are put into the chunk they end (trailing_error), so they
/// surface in file order after every record before them.
class RecordChunker {
 public:
  RecordChunker(std::string path, std::size_t chunk_bytes);
  ~RecordChunker();
  RecordChunker(const RecordChunker&) = delete;
  RecordChunker& operator=(const RecordChunker&) = delete;

  /// Size of the file [bytes].
  std::uint64_t file_size() const { return file_size_; }
  /// Fills the next chunk; false when the table is finished (no records, no error left).
  bool next(RecordChunk& chunk);
  /// Hands a parsed chunk's buffer back for reuse by next() (thread-safe).
  void recycle(RecordChunk& chunk);

 private:
  enum class State : std::uint8_t { kStart, kFirst, kAfterRecord, kNext, kInRecord, kDone };
  struct Scan;  // in-record state
  std::size_t read_more(char* dst, std::size_t max_bytes);

  std::string path_;
  int fd_ = -1;
  std::size_t chunk_bytes_;
  std::uint64_t file_size_ = 0;
  std::uint64_t consumed_ = 0;  ///< file offset of the first byte not yet handed to a chunk
  std::string carry_;           ///< bytes after the last whole record, to be scanned again
  State state_ = State::kStart;
  std::int64_t records_ = 0;  ///< whole records handed out so far
  bool eof_ = false, failed_ = false;
  std::mutex pool_mutex_;
  std::vector<std::pair<std::unique_ptr<char[]>, std::size_t>> pool_;
};

}  // namespace sot::nuscenes::json

#pragma once
// Parsing the records of one chunk of a table (see json_chunks.hpp) into record structs.
// Internal to the nuscenes library.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "datasets/nuscenes/json_chunks.hpp"
#include "datasets/nuscenes/records.hpp"

namespace sot::nuscenes::detail {

/// The first bad record of a chunk.
struct RecordError {
  std::int64_t record = 0;  ///< table index
  std::string token;        ///< the record's token text, "" if it has no valid token
  std::string field;        ///< "" when not about one field
  std::string problem;

  /// "token <t>: field \"<f>\"" or "record <n>: field \"<f>\"" (InputError's `where`).
  std::string where() const;
};

/// A thread's parser state (a simdjson On-Demand parser), reused across chunks.
class ChunkParser {
 public:
  ChunkParser();
  ~ChunkParser();
  ChunkParser(const ChunkParser&) = delete;
  ChunkParser& operator=(const ChunkParser&) = delete;

  /// Parses the chunk's records into out[0, chunk.count()) (default-constructed records); on
  /// failure returns the first bad record's error (out is then partly filled).
  template <class Record>
  std::optional<RecordError> parse(const json::RecordChunk& chunk, Record* out);

 private:
  struct Impl;
  Impl* impl_;
};

/// A lower bound on the JSON text of one record of the table, separator included [bytes]; the
/// record count of a file is at most its size over this.
template <class Record>
std::size_t min_record_bytes();

/// The table's file name without ".json" ("sample_data").
template <class Record>
const char* table_name();

/// The table's file in `table_dir` (its bare name for an empty folder), as errors name it.
template <class Record>
std::string table_file(const std::string& table_dir) {
  const std::string name = std::string(table_name<Record>()) + ".json";
  return table_dir.empty() ? name : (std::filesystem::path(table_dir) / name).string();
}

/// A record's token as written in its table (visibility tokens are "1".."4", not 32 hex digits).
template <class Record>
std::string token_text(const Record& r) {
  if constexpr (std::is_same_v<Record, Visibility>) {
    return r.token;
  } else {
    return r.token.str();
  }
}

}  // namespace sot::nuscenes::detail

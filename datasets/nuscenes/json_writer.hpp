#pragma once
// Streams one table file in the layout of the devkit's files (Python's json.dump(indent=0):
// one key or array element per line, no indentation) straight from records, through a 1 MB
// buffer, into the project's one atomic writer (src/core/atomic_file.hpp): synced and renamed into
// place by commit(); an uncommitted file is removed.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>

#include "datasets/nuscenes/json_token.hpp"
#include "src/core/atomic_file.hpp"

namespace sot::nuscenes::json {

/// Thrown for a value JSON cannot hold (NaN, infinity); the caller names the record.
struct UnwritableValue {
  std::string field;
};

class TableWriter {
 public:
  explicit TableWriter(std::string path);
  TableWriter(const TableWriter&) = delete;
  TableWriter& operator=(const TableWriter&) = delete;

  /// Flushes, syncs and renames the file into place. Throws InputError on failure.
  void commit();

  void begin_table(bool empty) { raw(empty ? "[" : "[\n"); }
  void end_table(bool empty) { raw(empty ? "]" : "\n]"); }
  void begin_record(bool first) {
    raw(first ? "{\n" : ",\n{\n");
    first_field_ = true;
  }
  void end_record() { raw("\n}"); }

  /// `"name": ` preceded by the separator from the previous field.
  void key(std::string_view name) {
    reserve(name.size() + 6);
    if (!first_field_) put(",\n");
    first_field_ = false;
    put('"');
    put(name);
    put("\": ");
  }

  void token(const Token& t) {
    reserve(34);
    put('"');
    if (!t.is_null()) {
      format_token(t, buf_.get() + pos_);
      pos_ += 32;
    }
    put('"');
  }
  void string(std::string_view s);
  void integer(std::int64_t v) {
    reserve(24);
    pos_ = static_cast<std::size_t>(std::to_chars(buf_.get() + pos_, buf_.get() + pos_ + 24, v).ptr - buf_.get());
  }
  void boolean(bool b) { raw(b ? "true" : "false"); }
  /// Shortest round-trip form, with ".0" appended to integral values as Python writes floats.
  void number(double v, std::string_view field) {
    if (!std::isfinite(v)) throw UnwritableValue{std::string(field)};
    reserve(40);
    char* begin = buf_.get() + pos_;
    char* end = std::to_chars(begin, begin + 32, v).ptr;
    bool plain = true;
    for (const char* c = begin; c != end; ++c) plain &= (*c >= '0' && *c <= '9') || *c == '-';
    if (plain) {
      *end++ = '.';
      *end++ = '0';
    }
    pos_ = static_cast<std::size_t>(end - buf_.get());
  }
  /// Arrays of numbers, one element per line.
  template <class Range>
  void numbers(const Range& values, std::string_view field) {
    raw("[\n");
    bool first = true;
    for (double v : values) {
      if (!first) raw(",\n");
      first = false;
      number(v, field);
    }
    raw("\n]");
  }
  void raw(std::string_view s) {
    if (s.size() > kBuffer / 4) {
      flush();
      write_out(s.data(), s.size());
      return;
    }
    reserve(s.size());
    put(s);
  }

 private:
  static constexpr std::size_t kBuffer = std::size_t{1} << 20;
  void reserve(std::size_t n) {
    if (pos_ + n > kBuffer) flush();
  }
  void put(char c) { buf_[pos_++] = c; }
  void put(std::string_view s) {
    std::memcpy(buf_.get() + pos_, s.data(), s.size());
    pos_ += s.size();
  }
  void flush();
  void write_out(const char* data, std::size_t n);

  AtomicFileWriter out_;
  std::unique_ptr<char[]> buf_;
  std::size_t pos_ = 0;
  bool first_field_ = true;
};

}  // namespace sot::nuscenes::json

#pragma once
// Typed reads of one field's value from a simdjson On-Demand record, with the table reader's
// error wording. Every failure throws FieldError (field name + problem); the caller adds the
// file and the record's token. Internal to the nuscenes library (simdjson is a private
// dependency).
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <simdjson.h>

#include "datasets/nuscenes/json_token.hpp"
#include "src/core/error_text.hpp"

namespace sot::nuscenes::json {

namespace od = simdjson::ondemand;

struct FieldError {
  std::string field;    ///< JSON key ("" when the problem is between fields)
  std::string problem;  ///< what is wrong, in words
};

/// Throws FieldError{field, problem}.
[[noreturn]] void fail(std::string_view field, std::string problem);
/// Throws the error for `code` met while reading `expected` (e.g. "a string") from v.
[[noreturn]] void fail_read(od::value& v, std::string_view field, std::string_view expected,
                            simdjson::error_code code);

inline std::string_view read_string(od::value& v, std::string_view field) {
  std::string_view s;
  if (const auto code = v.get_string().get(s)) fail_read(v, field, "a string", code);
  return s;
}

/// Throws the error for a string that is not 32 hex digits (raw: text after the opening quote).
[[noreturn]] void fail_token(const char* raw, std::string_view field);

/// A token (32 hex digits, read straight from the JSON text: a token written with JSON escapes
/// is rejected). may_be_empty: "" gives Token::null() (empty links); otherwise "" is an error.
inline Token read_token(od::value& v, std::string_view field, bool may_be_empty) {
  od::raw_json_string raw;
  if (const auto code = v.get_raw_json_string().get(raw)) fail_read(v, field, "a string", code);
  const char* p = raw.raw();  // the document is padded: reading 33 bytes from here is safe
  if (p[0] == '"') {
    if (!may_be_empty) fail(field, "empty token");
    return Token::null();
  }
  if (p[32] == '"') {  // 32 hex digits cannot contain a quote, so this is the whole string
    bool ok_hi = false, ok_lo = false;
    const Token t{detail::parse_hex16(p, ok_hi), detail::parse_hex16(p + 16, ok_lo)};
    if (ok_hi && ok_lo && !t.is_null()) return t;
  }
  fail_token(p, field);
}

inline double read_double(od::value& v, std::string_view field) {
  double d = 0;
  if (const auto code = v.get_double().get(d)) fail_read(v, field, "a number", code);
  if (!std::isfinite(d)) fail(field, "number is not finite");
  return d;
}

inline std::int64_t read_int64(od::value& v, std::string_view field) {
  std::int64_t i = 0;
  if (const auto code = v.get_int64().get(i)) fail_read(v, field, "an integer", code);
  return i;
}

int read_int(od::value& v, std::string_view field);

inline bool read_bool(od::value& v, std::string_view field) {
  bool b = false;
  if (const auto code = v.get_bool().get(b)) fail_read(v, field, "a boolean", code);
  return b;
}

/// An array of exactly out.size() numbers.
template <std::size_t N>
void read_doubles(od::value& v, std::string_view field, std::array<double, N>& out) {
  od::array array;
  if (const auto code = v.get_array().get(array)) fail_read(v, field, "an array", code);
  std::size_t k = 0;
  for (auto element : array) {
    od::value item;
    if (std::move(element).get(item) != simdjson::SUCCESS) fail(field, "malformed JSON");
    if (k == N) fail(field, "expected an array of " + std::to_string(N) + " numbers, found more");
    double d = 0;
    if (const auto code = item.get_double().get(d)) fail_read(item, field, "a number", code);
    if (!std::isfinite(d)) fail(field, "number is not finite");
    out[k++] = d;
  }
  if (k != N) fail(field, "expected an array of " + std::to_string(N) + " numbers, found " + std::to_string(k));
}

/// camera_intrinsic: [] (none) or a 3x3 nested list of numbers, row by row.
std::optional<Eigen::Matrix3d> read_intrinsic(od::value& v, std::string_view field);

/// A list of non-empty tokens (attribute_tokens).
std::vector<Token> read_token_list(od::value& v, std::string_view field);

/// Consumes a value of an unknown field, checking that it is well-formed JSON.
void skip_value(od::value& v, std::string_view field);

/// A table's field names, each also stored with its closing quote and zero padding so that a
/// raw JSON key can be compared eight bytes at a time.
template <std::size_t N>
struct FieldNames {
  explicit FieldNames(const std::array<std::string_view, N>& list) : names(list) {
    for (std::size_t k = 0; k < N; ++k) {
      padded[k].fill(0);
      std::memcpy(padded[k].data(), list[k].data(), list[k].size());  // names are < 31 bytes
      padded[k][list[k].size()] = '"';
    }
  }
  /// True if the raw key text (after its opening quote; padded document) is names[k].
  bool raw_equals(const char* raw, std::size_t k) const {
    const std::size_t size = names[k].size() + 1;  // with the closing quote
    for (std::size_t i = 0; i < size; i += 8) {
      std::uint64_t a, b;
      std::memcpy(&a, raw + i, 8);
      std::memcpy(&b, padded[k].data() + i, 8);
      const std::size_t rest = size - i;
      const std::uint64_t mask = rest >= 8 ? ~std::uint64_t{0} : (std::uint64_t{1} << (8 * rest)) - 1;
      if ((a ^ b) & mask) return false;
    }
    return true;
  }

  std::array<std::string_view, N> names;
  std::array<std::array<char, 32>, N> padded{};
};

/// Bitset of the fields seen in one record, with lookup of a key among a table's field names
/// (tried in file order first, so the usual lookup is one comparison).
template <std::size_t N>
class FieldMatcher {
 public:
  explicit FieldMatcher(const FieldNames<N>& names) : names_(names) {}

  /// Index of the raw key among the names, or -1.
  int find_raw(const char* raw) const {
    if (next_ < N && names_.raw_equals(raw, next_)) return static_cast<int>(next_);
    for (std::size_t i = 0; i < N; ++i) {
      if (names_.raw_equals(raw, i)) return static_cast<int>(i);
    }
    return -1;
  }
  /// Index of an unescaped key among the names, or -1.
  int find(std::string_view key) const {
    for (std::size_t i = 0; i < N; ++i) {
      if (names_.names[i] == key) return static_cast<int>(i);
    }
    return -1;
  }
  /// Records field k as seen; a repeated key is an error.
  void see(int k) {
    const std::uint32_t bit = 1u << k;
    if (seen_ & bit) fail(names_.names[static_cast<std::size_t>(k)], "appears twice in the record");
    seen_ |= bit;
    next_ = static_cast<std::size_t>(k) + 1;
  }

  bool seen(int k) const { return (seen_ >> k) & 1u; }
  /// Throws for the first name in `required` (a bit mask over names) that was not seen.
  void require(std::uint32_t required) const {
    const std::uint32_t missing = required & ~seen_;
    if (missing) fail(names_.names[static_cast<std::size_t>(__builtin_ctz(missing))], "missing");
  }

 private:
  const FieldNames<N>& names_;
  std::uint32_t seen_ = 0;
  std::size_t next_ = 0;
};

/// The raw key text up to its closing quote (for messages).
std::string raw_key_text(const char* raw);

/// Calls fn(key_index, value) for each known field of obj; unknown fields are validated and
/// skipped. Malformed JSON between fields throws FieldError.
template <std::size_t N, class Fn>
void for_each_field(od::object& obj, FieldMatcher<N>& matcher, Fn&& fn) {
  const char* last_key = nullptr;
  for (auto item : obj) {
    od::field field;
    if (std::move(item).get(field) != simdjson::SUCCESS) {
      fail("", last_key == nullptr ? std::string("malformed JSON")
                                   : "malformed JSON after field " + quote_for_error(raw_key_text(last_key)));
    }
    const char* raw = field.key().raw();
    int k = matcher.find_raw(raw);
    std::string_view key;
    if (k < 0) {  // unknown, or a known key written with escapes
      if (field.unescaped_key().get(key) != simdjson::SUCCESS) fail("", "malformed JSON (bad key)");
      k = matcher.find(key);
    }
    last_key = raw;
    od::value value = field.value();
    if (k < 0) {
      skip_value(value, key);
    } else {
      matcher.see(k);
      fn(k, value);
    }
  }
}

}  // namespace sot::nuscenes::json

#pragma once
// Typed reads of one field's value from a simdjson On-Demand record, with the table reader's
// error wording. Every failure throws FieldError (field name + problem); the caller adds the
// file and the record's token. Internal to the nuscenes library (simdjson is a private
// dependency).
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <simdjson.h>

#include "datasets/nuscenes/json_token.hpp"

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

/// A token (32 hex digits). may_be_empty: "" gives Token::null() (empty links); otherwise ""
/// is an error.
inline Token read_token(od::value& v, std::string_view field, bool may_be_empty) {
  const std::string_view s = read_string(v, field);
  const std::optional<Token> t = parse_token(s);
  if (!t) fail(field, "malformed token \"" + std::string(s) + "\" (expected 32 hex digits)");
  if (t->is_null() && !may_be_empty) fail(field, "empty token");
  return *t;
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

/// Bitset of the fields seen in one record, with lookup of a key among a table's field names
/// (tried in file order first, so the usual lookup is one comparison).
template <std::size_t N>
class FieldMatcher {
 public:
  explicit constexpr FieldMatcher(const std::array<std::string_view, N>& names) : names_(names) {}

  /// Index of key among the names (or -1 for an unknown key); a repeated key is an error.
  int match(std::string_view key) {
    int k = -1;
    if (next_ < N && names_[next_] == key) {
      k = static_cast<int>(next_);
    } else {
      for (std::size_t i = 0; i < N; ++i) {
        if (names_[i] == key) {
          k = static_cast<int>(i);
          break;
        }
      }
      if (k < 0) return -1;
    }
    const std::uint32_t bit = 1u << k;
    if (seen_ & bit) fail(key, "appears twice in the record");
    seen_ |= bit;
    next_ = static_cast<std::size_t>(k) + 1;
    return k;
  }

  bool seen(int k) const { return (seen_ >> k) & 1u; }
  /// Throws for the first name in `required` (a bit mask over names) that was not seen.
  void require(std::uint32_t required) const {
    const std::uint32_t missing = required & ~seen_;
    if (missing) fail(names_[static_cast<std::size_t>(__builtin_ctz(missing))], "missing");
  }

 private:
  const std::array<std::string_view, N>& names_;
  std::uint32_t seen_ = 0;
  std::size_t next_ = 0;
};

/// Calls fn(key_index, value) for each field of obj (key_index -1: unknown key, already
/// validated and skipped). Malformed JSON between fields throws FieldError.
template <std::size_t N, class Fn>
void for_each_field(od::object& obj, FieldMatcher<N>& matcher, Fn&& fn) {
  std::string_view last_key;
  for (auto item : obj) {
    od::field field;
    if (std::move(item).get(field) != simdjson::SUCCESS) {
      fail("", last_key.empty() ? std::string("malformed JSON") : "malformed JSON after field \"" + std::string(last_key) + "\"");
    }
    std::string_view key;
    if (field.unescaped_key().get(key) != simdjson::SUCCESS) fail("", "malformed JSON (bad key)");
    const int k = matcher.match(key);
    last_key = key;
    od::value value = field.value();
    if (k < 0) {
      skip_value(value, key);
    } else {
      fn(k, value);
    }
  }
}

}  // namespace sot::nuscenes::json

#include "datasets/nuscenes/json_values.hpp"

#include <limits>

#include "src/core/error_text.hpp"

namespace sot::nuscenes::json {
namespace {

std::string found_type(od::value& v) {
  od::json_type type{};
  if (v.type().get(type) != simdjson::SUCCESS) return "malformed JSON";
  switch (type) {
    case od::json_type::array:
      return "an array";
    case od::json_type::object:
      return "an object";
    case od::json_type::number:
      return "a number";
    case od::json_type::string:
      return "a string";
    case od::json_type::boolean:
      return "a boolean";
    case od::json_type::null:
      return "null";
  }
  return "malformed JSON";
}

}  // namespace

void fail(std::string_view field, std::string problem) { throw FieldError{std::string(field), std::move(problem)}; }

void fail_read(od::value& v, std::string_view field, std::string_view expected, simdjson::error_code code) {
  if (code == simdjson::NUMBER_ERROR) fail(field, "invalid number (malformed, or too large to be finite)");
  if (code == simdjson::NUMBER_OUT_OF_RANGE) fail(field, "integer out of range");
  if (code != simdjson::INCORRECT_TYPE) fail(field, "malformed JSON");
  const std::string found = found_type(v);
  if (expected == "an integer" && found == "a number") {
    fail(field, "expected an integer, found a number that is not a 64-bit integer");
  }
  if (found == "malformed JSON" || found == expected) fail(field, "malformed JSON");
  fail(field, "expected " + std::string(expected) + ", found " + found);
}

std::string raw_key_text(const char* raw) {
  std::string text;
  for (const char* c = raw; *c != '"' && *c != 0; ++c) {
    if (*c == '\\' && c[1] != 0) text += *c++;
    text += *c;
  }
  return text;
}

void fail_token(const char* raw, std::string_view field) {
  const std::string text = raw_key_text(raw);
  if (text == std::string(32, '0')) fail(field, "the all-zero token is reserved (it stands for an empty link)");
  // The text is still JSON-escaped (it holds no control bytes): shown as written, cut if long.
  const std::string shown = text.size() <= 80 ? "\"" + text + "\"" : quote_for_error(text);
  fail(field, "malformed token " + shown + " (expected 32 hex digits)");
}

int read_int(od::value& v, std::string_view field) {
  const std::int64_t i = read_int64(v, field);
  if (i < std::numeric_limits<int>::min() || i > std::numeric_limits<int>::max()) {
    fail(field, "integer " + std::to_string(i) + " out of range");
  }
  return static_cast<int>(i);
}

std::optional<Eigen::Matrix3d> read_intrinsic(od::value& v, std::string_view field) {
  od::array rows;
  if (const auto code = v.get_array().get(rows)) fail_read(v, field, "an array", code);
  Eigen::Matrix3d k;
  int r = 0;
  for (auto row_item : rows) {
    od::value row;
    if (std::move(row_item).get(row) != simdjson::SUCCESS) fail(field, "malformed JSON");
    if (r == 3) fail(field, "expected [] or a 3x3 matrix, found more than 3 rows");
    std::array<double, 3> values{};
    od::array row_array;
    if (row.get_array().get(row_array) != simdjson::SUCCESS) fail(field, "expected [] or a 3x3 matrix (rows must be arrays)");
    int c = 0;
    for (auto cell_item : row_array) {
      od::value cell;
      if (std::move(cell_item).get(cell) != simdjson::SUCCESS) fail(field, "malformed JSON");
      if (c == 3) fail(field, "expected [] or a 3x3 matrix, found a row of more than 3");
      double d = 0;
      if (const auto code = cell.get_double().get(d)) fail_read(cell, field, "a number", code);
      if (!std::isfinite(d)) fail(field, "number is not finite");
      values[static_cast<std::size_t>(c++)] = d;
    }
    if (c != 3) fail(field, "expected [] or a 3x3 matrix, found a row of " + std::to_string(c));
    for (int j = 0; j < 3; ++j) k(r, j) = values[static_cast<std::size_t>(j)];
    ++r;
  }
  if (r == 0) return std::nullopt;
  if (r != 3) fail(field, "expected [] or a 3x3 matrix, found " + std::to_string(r) + " rows");
  return k;
}

std::vector<Token> read_token_list(od::value& v, std::string_view field) {
  od::array array;
  if (const auto code = v.get_array().get(array)) fail_read(v, field, "an array", code);
  std::vector<Token> tokens;
  for (auto element : array) {
    od::value item;
    if (std::move(element).get(item) != simdjson::SUCCESS) fail(field, "malformed JSON");
    tokens.push_back(read_token(item, field, /*may_be_empty=*/false));
  }
  return tokens;
}

void skip_value(od::value& v, std::string_view field) {
  od::json_type type{};
  if (v.type().get(type) != simdjson::SUCCESS) fail(field, "malformed JSON");
  switch (type) {
    case od::json_type::array: {
      od::array array;
      if (v.get_array().get(array) != simdjson::SUCCESS) fail(field, "malformed JSON");
      for (auto element : array) {
        od::value item;
        if (std::move(element).get(item) != simdjson::SUCCESS) fail(field, "malformed JSON");
        skip_value(item, field);
      }
      return;
    }
    case od::json_type::object: {
      od::object object;
      if (v.get_object().get(object) != simdjson::SUCCESS) fail(field, "malformed JSON");
      for (auto item : object) {
        od::field f;
        if (std::move(item).get(f) != simdjson::SUCCESS) fail(field, "malformed JSON");
        std::string_view key;
        if (f.unescaped_key().get(key) != simdjson::SUCCESS) fail(field, "malformed JSON");
        od::value inner = f.value();
        skip_value(inner, field);
      }
      return;
    }
    case od::json_type::number: {
      double d = 0;
      if (v.get_double().get(d) != simdjson::SUCCESS) {
        // Integers beyond double's range are valid JSON; anything else is not.
        od::number n;
        if (v.get_number().get(n) != simdjson::SUCCESS) fail(field, "invalid number (malformed, or too large to be finite)");
      }
      return;
    }
    case od::json_type::string: {
      std::string_view s;
      if (v.get_string().get(s) != simdjson::SUCCESS) fail(field, "malformed JSON");
      return;
    }
    case od::json_type::boolean: {
      bool b = false;
      if (v.get_bool().get(b) != simdjson::SUCCESS) fail(field, "malformed JSON");
      return;
    }
    case od::json_type::null: {
      bool is_null = false;
      if (v.is_null().get(is_null) != simdjson::SUCCESS || !is_null) fail(field, "malformed JSON");
      return;
    }
  }
}

}  // namespace sot::nuscenes::json

#include "src/core/params.hpp"

#include <algorithm>
#include <cmath>

#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"

namespace sot::params {
namespace {

using json = nlohmann::json;

// Builds the DOM from nlohmann's SAX events, so that a parse error keeps its byte position (the
// DOM parser throws a number overflow without one) and a key given twice is caught.
class DomBuilder {
 public:
  explicit DomBuilder(json& root) : root_(root) {}

  bool null() { return put(nullptr); }
  bool boolean(bool b) { return put(b); }
  bool number_integer(json::number_integer_t v) { return put(v); }
  bool number_unsigned(json::number_unsigned_t v) { return put(v); }
  bool number_float(json::number_float_t v, const std::string& /*text*/) { return put(v); }
  bool string(std::string& s) { return put(std::move(s)); }
  bool binary(json::binary_t& b) { return put(json::binary(std::move(b))); }
  bool start_object(std::size_t /*elements*/) { return open(json::object()); }
  bool start_array(std::size_t /*elements*/) { return open(json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(std::string& k) {
    if (stack_.back().node->contains(k)) {
      duplicate_path = child_path(k);
      return false;
    }
    key_ = std::move(k);
    return true;
  }
  bool parse_error(std::size_t position, const std::string& /*token*/, const json::exception& e) {
    error_position = position;
    error_text = e.what();
    error_id = e.id;
    return false;
  }

  std::size_t error_position = 0;
  std::string error_text, duplicate_path;
  int error_id = 0;

 private:
  struct Open {
    json* node;
    std::string path;
  };

  std::string child_path(const std::string& k) const {
    const std::string& base = stack_.back().path;
    return base.empty() ? k : base + "." + k;
  }
  // Where the next value goes, and its path.
  std::pair<json*, std::string> slot() {
    if (stack_.empty()) return {&root_, ""};
    Open& top = stack_.back();
    if (top.node->is_array()) {
      const std::string path = top.path + "[" + std::to_string(top.node->size()) + "]";
      top.node->push_back(nullptr);
      return {&top.node->back(), path};
    }
    return {&(*top.node)[key_], child_path(key_)};
  }
  template <class V>
  bool put(V&& v) {
    *slot().first = json(std::forward<V>(v));
    return true;
  }
  bool open(json container) {
    auto [node, path] = slot();
    *node = std::move(container);
    stack_.push_back({node, std::move(path)});
    return true;
  }
  bool close() {
    stack_.pop_back();
    return true;
  }

  json& root_;
  std::vector<Open> stack_;  // pointers stay valid: only the innermost open container grows
  std::string key_;
};

// nlohmann's position is the count of bytes read, the offending one included.
std::string line_column(std::string_view text, std::size_t position) {
  position = std::min(position, text.size());
  const std::string_view before = text.substr(0, position);
  const std::size_t line = 1 + static_cast<std::size_t>(std::count(before.begin(), before.end(), '\n'));
  const std::size_t last_newline = before.rfind('\n');
  const std::size_t column = last_newline == std::string_view::npos ? position : position - last_newline - 1;
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// "[json.exception.parse_error.101] parse error at line 1, column 2: syntax error ..." -> "syntax error ..."
std::string strip_prefix(std::string what) {
  if (const auto bracket = what.find("] "); what.rfind("[json.exception.", 0) == 0 && bracket != std::string::npos)
    what.erase(0, bracket + 2);
  if (what.rfind("parse error", 0) == 0)
    if (const auto colon = what.find(": "); colon != std::string::npos) what.erase(0, colon + 2);
  return what;
}

std::string number_text(double v) {
  if (std::isfinite(v) && v == std::floor(v) && std::abs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  return json(v).dump();
}

std::string describe_json_type(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned: return "the integer " + j.dump();
    case json::value_t::number_float: return "the number " + j.dump();
    case json::value_t::string: return "a string";
    case json::value_t::array: return "an array";
    case json::value_t::object: return "an object";
    default: return "binary data";
  }
}

[[noreturn]] void wrong_type(const Value& v, const std::string& expected) {
  v.fail("wrong type: expected " + expected + ", got " + describe_json_type(v.json()));
}

void check_range(const Value& v, double x, const Range& r) {
  if (!r.contains(x)) v.fail(number_text(x) + " is out of range (must be " + r.text() + ")");
}

}  // namespace

json parse(std::string_view text, const std::string& file) {
  json root;
  DomBuilder builder(root);
  if (json::sax_parse(text, &builder)) return root;
  if (!builder.duplicate_path.empty()) throw InputError(file, builder.duplicate_path, "key given twice");
  const std::string where = line_column(text, builder.error_position);
  std::string problem = strip_prefix(builder.error_text);
  if (builder.error_id == 406) {  // number overflow
    const auto open = problem.find('\''), close = problem.rfind('\'');
    std::string number = open != std::string::npos && close > open ? problem.substr(open + 1, close - open - 1) : "";
    if (number.size() > 80) number = number.substr(0, 80) + "... (" + std::to_string(number.size()) + " characters)";  // a 3 MB number
    problem = "number " + number + " is outside the range of a double";
  } else {
    // nlohmann quotes the last token read, which may be megabytes long.
    if (problem.size() > 300) problem = problem.substr(0, 300) + "... (" + std::to_string(problem.size()) + " bytes)";
    problem = "malformed JSON: " + problem;
  }
  throw InputError(file, where, problem);
}

json load(const std::string& path) {
  constexpr std::size_t kMaxStreamedConfig = std::size_t{64} << 20;  // configs are kilobytes
  return parse(read_file(path, kMaxStreamedConfig), path);
}

// ---------------------------------------------------------------------------------------------

bool Range::contains(double v) const {
  if (std::isnan(v)) return false;
  if (min_open ? !(v > min) : !(v >= min)) return false;
  if (max_open ? !(v < max) : !(v <= max)) return false;
  return true;
}

bool Range::unbounded() const { return std::isinf(min) && min < 0 && std::isinf(max) && max > 0; }

std::string Range::text() const {
  const bool has_min = !(std::isinf(min) && min < 0), has_max = !(std::isinf(max) && max > 0);
  if (has_min && has_max && !min_open && !max_open) return number_text(min) + ".." + number_text(max);
  std::string out;
  if (has_min) out += (min_open ? "> " : ">= ") + number_text(min);
  if (has_max) out += (out.empty() ? "" : " and ") + std::string(max_open ? "< " : "<= ") + number_text(max);
  return out;
}

Check Check::one_of(std::vector<std::string> allowed) {
  Check c;
  c.choices = std::move(allowed);
  return c;
}

Check Check::count(std::size_t n, Range element) {
  Check c(element);
  c.min_size = c.max_size = n;
  return c;
}

Check Check::non_empty() {
  Check c;
  c.min_size = 1;
  return c;
}

std::string Check::text() const {
  std::vector<std::string> parts;
  // Sizes count a string's characters or a list's elements.
  constexpr std::size_t kAny = std::numeric_limits<std::size_t>::max();
  if (min_size == max_size) parts.push_back("size " + std::to_string(min_size));
  else if (min_size == 1 && max_size == kAny) parts.push_back("not empty");
  else if (max_size != kAny) parts.push_back("size " + std::to_string(min_size) + ".." + std::to_string(max_size));
  else if (min_size > 0) parts.push_back("size >= " + std::to_string(min_size));
  if (!range.unbounded()) parts.push_back(range.text());
  if (!choices.empty()) {
    std::string list = "one of: ";
    for (std::size_t i = 0; i < choices.size(); ++i) list += (i ? ", " : "") + choices[i];
    parts.push_back(list);
  }
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : "; ") + p;
  return out;
}

// ---------------------------------------------------------------------------------------------

Value::Value(const nlohmann::json& j, std::string file, std::string path) : j_(&j), file_(std::move(file)), path_(std::move(path)) {}

std::string Value::path_of(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}
std::string Value::path_of(std::size_t index) const { return path_ + "[" + std::to_string(index) + "]"; }

void Value::fail(const std::string& problem) const { throw InputError(file_, path_, problem); }
void Value::fail_at(std::string_view key, const std::string& problem) const { throw InputError(file_, path_of(key), problem); }

const Value& Value::expect_object() const {
  if (!j_->is_object()) wrong_type(*this, "an object");
  return *this;
}

bool Value::has(std::string_view key) const {
  expect_object();
  return j_->find(key) != j_->end();
}

Value Value::at(std::string_view key) const {
  expect_object();
  const auto it = j_->find(key);
  if (it == j_->end()) fail("missing field \"" + std::string(key) + "\"");
  return Value(*it, file_, path_of(key));
}

std::optional<Value> Value::find(std::string_view key) const {
  expect_object();
  const auto it = j_->find(key);
  if (it == j_->end()) return std::nullopt;
  return Value(*it, file_, path_of(key));
}

void Value::allow_only(const std::vector<std::string>& known) const {
  expect_object();
  for (const auto& [key, member] : j_->items()) {
    if (key == "about" || key == "comment") {
      if (!member.is_string()) Value(member, file_, path_of(key)).fail("wrong type: expected a string (a note for readers)");
      continue;
    }
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    const std::string near = nearest_key(key, known);
    fail_at(key, "unknown key '" + key + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)"));
  }
}

std::vector<std::pair<std::string, Value>> Value::members() const {
  expect_object();
  std::vector<std::pair<std::string, Value>> out;
  for (const auto& [key, member] : j_->items()) out.emplace_back(key, Value(member, file_, path_of(key)));
  return out;
}

const Value& Value::expect_array() const {
  if (!j_->is_array()) wrong_type(*this, "an array");
  return *this;
}

std::size_t Value::size() const { return expect_array().j_->size(); }

Value Value::at(std::size_t index) const {
  if (index >= size()) fail("has no element " + std::to_string(index));
  return Value((*j_)[index], file_, path_of(index));
}

std::vector<Value> Value::elements() const {
  std::vector<Value> out;
  for (std::size_t i = 0; i < size(); ++i) out.push_back(at(i));
  return out;
}

// ---------------------------------------------------------------------------------------------

namespace detail {

bool read_bool(const Value& v) {
  if (!v.json().is_boolean()) wrong_type(v, "true or false");
  return v.json().get<bool>();
}

std::int64_t read_integer(const Value& v, double lo, double hi, const Check& check) {
  const json& j = v.json();
  if (!j.is_number_integer()) wrong_type(v, "an integer");
  if (j.is_number_unsigned() && j.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
    v.fail(j.dump() + " is out of range (larger than a 64-bit signed integer)");
  const std::int64_t x = j.get<std::int64_t>();
  const double d = static_cast<double>(x);
  if (d < lo || d > hi) v.fail(std::to_string(x) + " is out of range (must be " + Range::between(lo, hi).text() + ")");
  if (!check.range.contains(d)) v.fail(std::to_string(x) + " is out of range (must be " + check.range.text() + ")");
  return x;
}

std::uint64_t read_unsigned(const Value& v, const Check& check) {
  const json& j = v.json();
  if (!j.is_number_integer()) wrong_type(v, "an integer");
  if (!j.is_number_unsigned()) v.fail(j.dump() + " is out of range (must be >= 0)");
  const std::uint64_t x = j.get<std::uint64_t>();
  if (!check.range.contains(static_cast<double>(x)))
    v.fail(std::to_string(x) + " is out of range (must be " + check.range.text() + ")");
  return x;
}

double read_number(const Value& v, double lo, double hi, const Check& check) {
  const json& j = v.json();
  if (!j.is_number()) wrong_type(v, "a number");
  const double x = j.get<double>();
  if (!std::isfinite(x)) v.fail("is not a finite number");
  if (x < lo || x > hi) v.fail(number_text(x) + " is outside the range of its type");
  check_range(v, x, check.range);
  return x;
}

std::string read_string(const Value& v, const Check& check) {
  if (!v.json().is_string()) wrong_type(v, "a string");
  std::string s = v.json().get<std::string>();
  if (s.size() < check.min_size) v.fail(check.min_size == 1 ? "must not be empty" : "is shorter than " + std::to_string(check.min_size) + " characters");
  if (s.size() > check.max_size) v.fail("is longer than " + std::to_string(check.max_size) + " characters");
  if (!check.choices.empty() && std::find(check.choices.begin(), check.choices.end(), s) == check.choices.end()) {
    std::string list;
    for (const auto& c : check.choices) list += (list.empty() ? "" : ", ") + c;
    v.fail("\"" + s + "\" is not one of: " + list);
  }
  return s;
}

void check_count(const Value& v, const Check& check) {
  const std::size_t n = v.size();
  if (check.min_size == check.max_size && n != check.min_size)
    v.fail("has " + std::to_string(n) + " elements, expected " + std::to_string(check.min_size));
  if (n < check.min_size) v.fail("has " + std::to_string(n) + " elements, expected at least " + std::to_string(check.min_size));
  if (n > check.max_size) v.fail("has " + std::to_string(n) + " elements, expected at most " + std::to_string(check.max_size));
}

Check element_check(const Check& check) {
  Check each;
  each.range = check.range;
  each.choices = check.choices;
  return each;
}

}  // namespace detail

std::string nearest_key(std::string_view key, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const auto& candidate : known) {
    // Edit distance with adjacent transpositions ("widht" -> "width" is one edit).
    const std::size_t n = key.size(), m = candidate.size();
    std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
    for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= n; ++i)
      for (std::size_t j = 1; j <= m; ++j) {
        d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (key[i - 1] == candidate[j - 1] ? 0 : 1)});
        if (i > 1 && j > 1 && key[i - 1] == candidate[j - 2] && key[i - 2] == candidate[j - 1])
          d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    if (d[n][m] < best_distance) best_distance = d[n][m], best = candidate;
  }
  return best_distance <= 1 + key.size() / 6 ? best : std::string();
}

}  // namespace sot::params

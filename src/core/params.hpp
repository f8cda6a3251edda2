#pragma once
// The one reader of JSON parameters and small JSON data files.
//
// A component declares its parameters once, in a Schema: key, member, unit, description and
// bounds; the default is the member's initialiser. The schema fills the struct from a JSON object
// (keys not given keep their defaults), rejects unknown keys by name with the nearest known key as
// a suggestion, names wrong types and out-of-range values, and prints the defaults: as plain
// values that read back to the same struct, or described with units and bounds (TrackEval's
// get_default_*_config). Data files (mask files, the rig, the paper's tables) have no defaults;
// they use the same typed access through Value. Every error is an InputError naming the file,
// the key path ("world.lane_width_m", "instances[3].score") or "line L, column C", and the problem.
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace sot::params {

/// Parses JSON text. Malformed JSON and a number outside the range of a double (1e999) are
/// InputErrors naming `file` and "line L, column C"; a key given twice in one object is one
/// naming the key's path.
nlohmann::json parse(std::string_view text, const std::string& file);
/// Reads a file (sot::read_file's errors; from a pipe or device at most 64 MiB) and parses it.
nlohmann::json load(const std::string& path);

/// An interval of allowed numbers, closed unless an end is open.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false, max_open = false;

  static constexpr Range between(double lo, double hi) { return {lo, hi, false, false}; }
  static constexpr Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }
  static constexpr Range above(double lo) { return {lo, std::numeric_limits<double>::infinity(), true, false}; }
  static constexpr Range at_most(double hi) { return {-std::numeric_limits<double>::infinity(), hi, false, false}; }

  bool contains(double v) const;
  bool unbounded() const;
  /// "0..1", ">= 1", "> 0", "<= 100" ("" when unbounded).
  std::string text() const;
};

/// What a value must satisfy besides its type: a range (numbers, and each number of a list), a
/// set of choices (strings, and each string of a list), and a size (characters of a string,
/// elements of a list).
struct Check {
  Range range;
  std::vector<std::string> choices;
  std::size_t min_size = 0, max_size = std::numeric_limits<std::size_t>::max();

  Check() = default;
  Check(Range r) : range(r) {}  // NOLINT(google-explicit-constructor): field(..., Range::between(0, 1))

  static Check one_of(std::vector<std::string> allowed);
  static Check count(std::size_t n, Range element = {});
  static Check non_empty();
  /// "0..1", "one of: val, trainval", "size 6; 0..1" ("" when anything goes).
  std::string text() const;
};

/// One JSON value inside a document, with the file and the key path that name it in errors.
/// It refers to the JSON value, which must outlive it.
class Value {
 public:
  Value(const nlohmann::json& j, std::string file, std::string path = {});

  const nlohmann::json& json() const { return *j_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  std::string path_of(std::string_view key) const;
  std::string path_of(std::size_t index) const;

  /// Throw InputError(file, path, problem), or with the path of `key` inside this object.
  [[noreturn]] void fail(const std::string& problem) const;
  [[noreturn]] void fail_at(std::string_view key, const std::string& problem) const;

  // Objects. Every member function fails when the value is not an object.
  const Value& expect_object() const;
  bool has(std::string_view key) const;
  /// A required member: fails with `missing field "key"` when absent.
  Value at(std::string_view key) const;
  std::optional<Value> find(std::string_view key) const;
  /// Rejects every key outside `known` ("about" and "comment", strings, are always allowed):
  /// "unknown key 'lane_widht_m' (did you mean 'lane_width_m'?)".
  void allow_only(const std::vector<std::string>& known) const;
  std::vector<std::pair<std::string, Value>> members() const;

  // Arrays. Every member function fails when the value is not an array.
  const Value& expect_array() const;
  std::size_t size() const;
  Value at(std::size_t index) const;
  std::vector<Value> elements() const;

  /// The value as T (bool, an integer type, float, double, std::string, std::vector<U>,
  /// std::array<U, N>), checked against its type's limits and `check`.
  template <class T>
  T as(const Check& check = {}) const;
  /// at(key).as<T>(check).
  template <class T>
  T get(std::string_view key, const Check& check = {}) const {
    return at(key).as<T>(check);
  }

 private:
  const nlohmann::json* j_;
  std::string file_, path_;
};

namespace detail {
// Typed reads with every check; templates below reduce every type to these.
bool read_bool(const Value& v);
std::int64_t read_integer(const Value& v, double lo, double hi, const Check& check);
std::uint64_t read_unsigned(const Value& v, const Check& check);
double read_number(const Value& v, double lo, double hi, const Check& check);
std::string read_string(const Value& v, const Check& check);
void check_count(const Value& v, const Check& check);
/// The member check of a list's element: the list's range and choices, no size.
Check element_check(const Check& check);

template <class T>
struct is_std_vector : std::false_type {};
template <class U, class A>
struct is_std_vector<std::vector<U, A>> : std::true_type {};
template <class T>
struct is_std_array : std::false_type {};
template <class U, std::size_t N>
struct is_std_array<std::array<U, N>> : std::true_type {};

template <class T>
std::string type_name() {
  if constexpr (std::is_same_v<T, bool>) return "boolean";
  else if constexpr (std::is_integral_v<T>) return "integer";
  else if constexpr (std::is_floating_point_v<T>) return "number";
  else if constexpr (std::is_same_v<T, std::string>) return "string";
  else if constexpr (is_std_vector<T>::value || is_std_array<T>::value) return "list of " + type_name<typename T::value_type>();
  else static_assert(sizeof(T) == 0, "unsupported parameter type");
}
}  // namespace detail

template <class T>
T Value::as(const Check& check) const {
  if constexpr (std::is_same_v<T, bool>) {
    return detail::read_bool(*this);
  } else if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T> && sizeof(T) == 8) {
    return static_cast<T>(detail::read_unsigned(*this, check));
  } else if constexpr (std::is_integral_v<T>) {
    return static_cast<T>(detail::read_integer(*this, static_cast<double>(std::numeric_limits<T>::min()),
                                               static_cast<double>(std::numeric_limits<T>::max()), check));
  } else if constexpr (std::is_floating_point_v<T>) {
    return static_cast<T>(detail::read_number(*this, -static_cast<double>(std::numeric_limits<T>::max()),
                                              static_cast<double>(std::numeric_limits<T>::max()), check));
  } else if constexpr (std::is_same_v<T, std::string>) {
    return detail::read_string(*this, check);
  } else if constexpr (detail::is_std_vector<T>::value) {
    detail::check_count(*this, check);
    const Check each = detail::element_check(check);
    T out;
    out.reserve(size());
    for (std::size_t i = 0; i < size(); ++i) out.push_back(at(i).template as<typename T::value_type>(each));
    return out;
  } else if constexpr (detail::is_std_array<T>::value) {
    Check exact = check;
    exact.min_size = exact.max_size = std::tuple_size_v<T>;
    detail::check_count(*this, exact);
    const Check each = detail::element_check(check);
    T out{};
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = at(i).template as<typename T::value_type>(each);
    return out;
  } else {
    static_assert(sizeof(T) == 0, "unsupported parameter type");
  }
}

/// The parameters of one component (a struct S): read from JSON with defaults, written back,
/// described. Declared once, usually in a function-local static.
template <class S>
class Schema {
 public:
  /// A parameter: `key` fills `member`; `unit` in brackets-free words ("m", "deg", "1/100 m",
  /// "" for none); `about` says what it is.
  template <class T>
  Schema& field(std::string key, T S::*member, std::string unit, std::string about, Check check = {}) {
    return add<T>(std::move(key), member, std::move(unit), std::move(about), std::move(check), false);
  }
  /// A parameter that every file must give (its member's initialiser is only printed).
  template <class T>
  Schema& required(std::string key, T S::*member, std::string unit, std::string about, Check check = {}) {
    return add<T>(std::move(key), member, std::move(unit), std::move(about), std::move(check), true);
  }
  /// A nested block of parameters with its own schema.
  template <class B>
  Schema& block(std::string key, B S::*member, const Schema<B>& schema) {
    Entry e;
    e.key = std::move(key);
    e.read = [member, schema](const Value& v, S& s) { schema.read(v, s.*member); };
    e.write = [member, schema](const S& s) { return schema.to_json(s.*member); };
    e.describe = [member, schema](const S& s) { return schema.describe(s.*member); };
    entries_.push_back(std::move(e));
    return *this;
  }
  /// A check across parameters, run after the block is read: it calls v.fail_at(key, problem).
  Schema& rule(std::function<void(const S&, const Value& v)> check) {
    rules_.push_back(std::move(check));
    return *this;
  }

  /// Fills `out` from the object `v`; keys not given keep their values in `out`.
  void read(const Value& v, S& out) const {
    v.expect_object();
    v.allow_only(keys());
    for (const Entry& e : entries_) {
      if (const auto member = v.find(e.key)) {
        e.read(*member, out);
      } else if (e.required) {
        v.fail("missing field \"" + e.key + "\"");
      }
    }
    for (const auto& r : rules_) r(out, v);
  }
  /// S{} filled from `v`.
  S read(const Value& v) const {
    S s{};
    read(v, s);
    return s;
  }
  S read(const nlohmann::json& j, const std::string& file) const { return read(Value(j, file)); }

  /// The values of `s` as JSON (reads back to `s`).
  nlohmann::json to_json(const S& s) const {
    nlohmann::json j = nlohmann::json::object();
    for (const Entry& e : entries_) j[e.key] = e.write(s);
    return j;
  }
  /// Every parameter, in declaration order, with its default (from `defaults`), type, unit,
  /// allowed values and description.
  nlohmann::ordered_json describe(const S& defaults = S{}) const {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (const Entry& e : entries_) j[e.key] = e.describe(defaults);
    return j;
  }
  std::vector<std::string> keys() const {
    std::vector<std::string> k;
    for (const Entry& e : entries_) k.push_back(e.key);
    return k;
  }

 private:
  struct Entry {
    std::string key;
    bool required = false;
    std::function<void(const Value&, S&)> read;
    std::function<nlohmann::json(const S&)> write;
    std::function<nlohmann::ordered_json(const S&)> describe;
  };

  template <class T>
  Schema& add(std::string key, T S::*member, std::string unit, std::string about, Check check, bool is_required) {
    Entry e;
    e.key = std::move(key);
    e.required = is_required;
    e.read = [member, check](const Value& v, S& s) { s.*member = v.as<T>(check); };
    e.write = [member](const S& s) { return nlohmann::json(s.*member); };
    e.describe = [member, check, unit, about, is_required](const S& s) {
      nlohmann::ordered_json d = {{"default", s.*member}, {"type", detail::type_name<T>()}};
      if (!unit.empty()) d["unit"] = unit;
      if (const std::string allowed = check.text(); !allowed.empty()) d["allowed"] = allowed;
      if (is_required) d["required"] = true;
      d["about"] = about;
      return d;
    };
    entries_.push_back(std::move(e));
    return *this;
  }

  std::vector<Entry> entries_;
  std::vector<std::function<void(const S&, const Value&)>> rules_;
};

/// The known key nearest to `key` by edit distance (insertions, deletions, substitutions and
/// swaps of neighbours), or "" when none is close (distance <= 1 + length / 6).
std::string nearest_key(std::string_view key, const std::vector<std::string>& known);

}  // namespace sot::params

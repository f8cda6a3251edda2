#include "eval/predictions.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>

#include <simdjson.h>

#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/core/transform.hpp"

namespace sot::eval {
namespace {

std::string line_name(int line) { return "line " + std::to_string(line); }

// Interns runs and variable sets while records are read.
class SetBuilder {
 public:
  SetBuilder(std::string file, std::string default_tracker) : default_tracker_(std::move(default_tracker)) {
    set_.file = std::move(file);
    var_index_[VarSet{}] = 0;
  }
  int run(std::string_view tracker, std::string_view variant) {
    RunKey key{tracker.empty() ? default_tracker_ : std::string(tracker), std::string(variant)};
    const auto [it, inserted] = run_index_.try_emplace(key, static_cast<int>(set_.runs.size()));
    if (inserted) set_.runs.push_back(std::move(key));
    return it->second;
  }
  int vars(VarSet v) {
    std::sort(v.begin(), v.end());
    const auto [it, inserted] = var_index_.try_emplace(v, static_cast<int>(set_.var_sets.size()));
    if (inserted) set_.var_sets.push_back(std::move(v));
    return it->second;
  }
  PredictionSet& set() { return set_; }

 private:
  std::string default_tracker_;
  PredictionSet set_;
  std::map<RunKey, int> run_index_;
  std::map<VarSet, int> var_index_;
};

// The parts of a box as read, validated into a Box.
struct BoxFields {
  double t[3] = {0, 0, 0}, s[3] = {0, 0, 0}, q[4] = {1, 0, 0, 0}, yaw = 0;
  bool has_t = false, has_s = false, has_q = false, has_yaw = false;
};

Box make_box(const BoxFields& f, const std::string& file, int line) {
  const std::string where = line_name(line);
  if (!f.has_t) throw InputError(file, where, "missing field 'translation'");
  if (!f.has_s) throw InputError(file, where, "missing field 'size'");
  if (f.has_q == f.has_yaw) throw InputError(file, where, "give exactly one of 'rotation' [w, x, y, z] and 'yaw'");
  for (double v : f.t)
    if (!std::isfinite(v)) throw InputError(file, where, "translation is not finite");
  for (double v : f.s) {
    if (!std::isfinite(v)) throw InputError(file, where, "size is not finite");
    if (v <= 0) throw InputError(file, where, "size [w, l, h] has a value <= 0 (degenerate box)");
  }
  Box b;
  b.center = Eigen::Vector3d(f.t[0], f.t[1], f.t[2]);
  b.wlh = Eigen::Vector3d(f.s[0], f.s[1], f.s[2]);
  if (f.has_yaw) {
    if (!std::isfinite(f.yaw)) throw InputError(file, where, "yaw is not finite");
    b.orientation = yaw_quaternion(f.yaw);
  } else {
    // A quaternion that is already unit (to 1e-12) is kept bit for bit, so a box written from the
    // ground truth reads back as the identical box; others are normalised (or rejected).
    const Eigen::Quaterniond raw(f.q[0], f.q[1], f.q[2], f.q[3]);
    try {
      b.orientation = quaternion_wxyz({f.q[0], f.q[1], f.q[2], f.q[3]});
      if (std::abs(raw.norm() - 1.0) <= 1e-12) b.orientation = raw;
    } catch (const std::invalid_argument&) {
      throw InputError(file, where, "rotation is not a finite unit quaternion [w, x, y, z]");
    }
  }
  return b;
}

Token parse_token(std::string_view text, const std::string& file, int line, std::string_view field) {
  const auto t = Token::parse(text);
  if (!t || t->is_null())
    throw InputError(file, line_name(line), "field '" + std::string(field) + "' is not a 32-hex token: '" + std::string(text) + "'");
  return *t;
}

// ---------------------------------------------------------------- JSON lines
template <std::size_t N>
void read_numbers(simdjson::ondemand::value v, double (&out)[N], const std::string& file, int line, std::string_view field) {
  std::size_t n = 0;
  for (auto element : v.get_array()) {
    if (n < N) out[n] = element.get_double();
    ++n;
  }
  if (n != N)
    throw InputError(file, line_name(line), "field '" + std::string(field) + "' must be an array of " + std::to_string(N) + " numbers");
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '\n')) s.remove_suffix(1);
  return s;
}

void parse_json_line(simdjson::ondemand::parser& parser, const char* data, std::size_t len, std::size_t capacity,
                     const std::string& file, int line, SetBuilder& builder) {
  using namespace simdjson;
  ondemand::document doc = parser.iterate(data, len, capacity);
  ondemand::object obj = doc.get_object();
  PredictionRecord rec;
  rec.line = line;
  BoxFields box;
  std::string_view tracker, variant;
  bool has_tracklet = false, has_sample = false;
  unsigned seen = 0;
  VarSet vars;
  for (auto field : obj) {
    const std::string_view key = field.unescaped_key();
    auto once = [&](unsigned bit) {
      if (seen & bit) throw InputError(file, line_name(line), "field '" + std::string(key) + "' appears twice");
      seen |= bit;
    };
    ondemand::value value = field.value();
    if (key == "tracklet_token") {
      once(1u << 0);
      rec.tracklet = parse_token(value.get_string(), file, line, key);
      has_tracklet = true;
    } else if (key == "sample_token") {
      once(1u << 1);
      rec.sample = parse_token(value.get_string(), file, line, key);
      has_sample = true;
    } else if (key == "translation") {
      once(1u << 2);
      read_numbers(value, box.t, file, line, key);
      box.has_t = true;
    } else if (key == "size") {
      once(1u << 3);
      read_numbers(value, box.s, file, line, key);
      box.has_s = true;
    } else if (key == "rotation") {
      once(1u << 4);
      read_numbers(value, box.q, file, line, key);
      box.has_q = true;
    } else if (key == "yaw") {
      once(1u << 5);
      box.yaw = value.get_double();
      box.has_yaw = true;
    } else if (key == "tracker") {
      once(1u << 6);
      tracker = value.get_string();
    } else if (key == "variant") {
      once(1u << 7);
      variant = value.get_string();
    } else if (key == "num_points_with_cues") {
      once(1u << 8);
      const std::int64_t n = value.get_int64();
      if (n < 0 || n > 100000000) throw InputError(file, line_name(line), "num_points_with_cues must be >= 0");
      rec.num_points_with_cues = static_cast<int>(n);
    } else if (key == "vars") {
      once(1u << 9);
      for (auto var : value.get_object()) {
        std::string name(var.unescaped_key().value());
        ondemand::value v = var.value();
        std::string text;
        switch (v.type()) {
          case ondemand::json_type::string: text = std::string(v.get_string().value()); break;
          case ondemand::json_type::number:
          case ondemand::json_type::boolean: text = std::string(trim(v.raw_json_token())); break;
          default:
            throw InputError(file, line_name(line), "vars." + name + " must be a string, number or boolean");
        }
        for (const auto& [n, _] : vars)
          if (n == name) throw InputError(file, line_name(line), "vars." + name + " appears twice");
        vars.emplace_back(std::move(name), std::move(text));
      }
    } else {
      throw InputError(file, line_name(line), "unknown field '" + std::string(key) + "'");
    }
  }
  if (doc.current_location().error() == simdjson::SUCCESS) throw InputError(file, line_name(line), "trailing content after the record");
  if (!has_tracklet) throw InputError(file, line_name(line), "missing field 'tracklet_token'");
  if (!has_sample) throw InputError(file, line_name(line), "missing field 'sample_token'");
  rec.box = make_box(box, file, line);
  rec.run = builder.run(tracker, variant);
  rec.vars = vars.empty() ? 0 : builder.vars(std::move(vars));
  builder.set().records.push_back(std::move(rec));
}

// ---------------------------------------------------------------- CSV
// Splits one CSV line; fields may be double-quoted ("" inside quotes is a quote).
std::vector<std::string> split_csv(std::string_view line, const std::string& file, int line_no) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false, was_quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          cur += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        cur += c;
      }
    } else if (c == '"' && cur.empty() && !was_quoted) {
      quoted = was_quoted = true;
    } else if (c == ',') {
      out.push_back(std::move(cur));
      cur.clear();
      was_quoted = false;
    } else {
      cur += c;
    }
  }
  if (quoted) throw InputError(file, line_name(line_no), "unterminated quote");
  out.push_back(std::move(cur));
  for (auto& f : out) {
    if (!f.empty() && f.back() == '\r') f.pop_back();
  }
  return out;
}

double parse_double(const std::string& text, const std::string& file, int line, const std::string& column) {
  double v = 0;
  const char* b = text.data();
  const char* e = b + text.size();
  if (b != e && *b == '+') ++b;
  const auto [p, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || p != e || text.empty())
    throw InputError(file, line_name(line), "column '" + column + "' is not a number: '" + text + "'");
  if (!std::isfinite(v)) throw InputError(file, line_name(line), "column '" + column + "' is not finite");
  return v;
}

enum Column { kTracker, kVariant, kTracklet, kSample, kX, kY, kZ, kW, kL, kH, kQw, kQx, kQy, kQz, kYaw, kCues, kVar };

}  // namespace

PredictionSet parse_predictions_jsonl(std::string_view text, const std::string& file, const std::string& default_tracker) {
  SetBuilder builder(file, default_tracker);
  const simdjson::padded_string padded(text);
  simdjson::ondemand::parser parser;
  const char* base = padded.data();
  const std::size_t size = padded.size();
  std::size_t pos = 0;
  int line = 0;
  while (pos < size) {
    ++line;
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = size;
    std::string_view content = trim(std::string_view(base + pos, end - pos));
    if (!content.empty()) {
      const std::size_t start = static_cast<std::size_t>(content.data() - base);
      try {
        parse_json_line(parser, base + start, content.size(), size + simdjson::SIMDJSON_PADDING - start, file, line, builder);
      } catch (const simdjson::simdjson_error& e) {
        throw InputError(file, line_name(line), std::string("malformed JSON: ") + simdjson::error_message(e.error()));
      }
    }
    pos = end + 1;
  }
  return std::move(builder.set());
}

PredictionSet parse_predictions_csv(std::string_view text, const std::string& file, const std::string& default_tracker) {
  SetBuilder builder(file, default_tracker);
  std::vector<Column> columns;
  std::vector<std::string> var_names;  // per column (for kVar)
  std::size_t pos = 0;
  int line = 0;
  bool header = true;
  while (pos < text.size()) {
    ++line;
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view raw = text.substr(pos, end - pos);
    pos = end + 1;
    if (trim(raw).empty()) continue;
    std::vector<std::string> fields = split_csv(raw, file, line);
    if (header) {
      header = false;
      static const std::map<std::string, Column> known = {
          {"tracker", kTracker}, {"variant", kVariant}, {"tracklet_token", kTracklet}, {"sample_token", kSample},
          {"x", kX}, {"y", kY}, {"z", kZ}, {"w", kW}, {"l", kL}, {"h", kH}, {"qw", kQw}, {"qx", kQx},
          {"qy", kQy}, {"qz", kQz}, {"yaw", kYaw}, {"num_points_with_cues", kCues}};
      unsigned seen = 0;
      for (const auto& name : fields) {
        const std::string col(trim(name));
        Column c;
        if (col.rfind("var.", 0) == 0 && col.size() > 4) {
          c = kVar;
        } else {
          const auto it = known.find(col);
          if (it == known.end()) throw InputError(file, "line 1 (header)", "unknown column '" + col + "'");
          c = it->second;
          if (seen & (1u << c)) throw InputError(file, "line 1 (header)", "column '" + col + "' appears twice");
          seen |= 1u << c;
        }
        columns.push_back(c);
        var_names.push_back(c == kVar ? col.substr(4) : std::string());
      }
      for (Column need : {kTracklet, kSample, kX, kY, kZ, kW, kL, kH})
        if (!(seen & (1u << need)))
          throw InputError(file, "line 1 (header)", "missing a required column (tracklet_token, sample_token, x, y, z, w, l, h)");
      const bool q = seen & (1u << kQw), y = seen & (1u << kYaw);
      if (q == y || (q && !((seen >> kQx) & (seen >> kQy) & (seen >> kQz) & 1u)))
        throw InputError(file, "line 1 (header)", "give either the columns qw, qx, qy, qz or the column yaw");
      continue;
    }
    if (fields.size() != columns.size())
      throw InputError(file, line_name(line), "has " + std::to_string(fields.size()) + " fields, the header has " +
                                                  std::to_string(columns.size()));
    PredictionRecord rec;
    rec.line = line;
    BoxFields box;
    std::string tracker, variant;
    VarSet vars;
    const char* names[] = {"tracker", "variant", "tracklet_token", "sample_token", "x", "y", "z", "w", "l", "h",
                           "qw", "qx", "qy", "qz", "yaw", "num_points_with_cues", "var"};
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const std::string& f = fields[i];
      const std::string col = names[columns[i]];
      switch (columns[i]) {
        case kTracker: tracker = f; break;
        case kVariant: variant = f; break;
        case kTracklet: rec.tracklet = parse_token(trim(f), file, line, col); break;
        case kSample: rec.sample = parse_token(trim(f), file, line, col); break;
        case kX: case kY: case kZ: box.t[columns[i] - kX] = parse_double(f, file, line, col); box.has_t = true; break;
        case kW: case kL: case kH: box.s[columns[i] - kW] = parse_double(f, file, line, col); box.has_s = true; break;
        case kQw: case kQx: case kQy: case kQz:
          box.q[columns[i] - kQw] = parse_double(f, file, line, col);
          box.has_q = true;
          break;
        case kYaw: box.yaw = parse_double(f, file, line, col); box.has_yaw = true; break;
        case kCues:
          if (!f.empty()) {
            const double n = parse_double(f, file, line, col);
            if (n < 0 || n != std::floor(n)) throw InputError(file, line_name(line), "num_points_with_cues must be an integer >= 0");
            rec.num_points_with_cues = static_cast<int>(n);
          }
          break;
        case kVar:
          if (!f.empty()) vars.emplace_back(var_names[i], f);
          break;
      }
    }
    rec.box = make_box(box, file, line);
    rec.run = builder.run(tracker, variant);
    rec.vars = vars.empty() ? 0 : builder.vars(std::move(vars));
    builder.set().records.push_back(std::move(rec));
  }
  return std::move(builder.set());
}

PredictionSet read_predictions(const std::string& path, const std::string& default_tracker) {
  const std::string text = read_file(path);
  if (std::filesystem::path(path).extension() == ".csv") return parse_predictions_csv(text, path, default_tracker);
  return parse_predictions_jsonl(text, path, default_tracker);
}

namespace {
void append_json_string(std::string& out, std::string_view s) {
  out += '"';
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += buf;
    } else {
      out += c;
    }
  }
  out += '"';
}
void append_number(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  out.append(buf, r.ptr);
}
bool looks_numeric(const std::string& s) {
  if (s.empty()) return false;
  double v;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size() && std::isfinite(v) && s.front() != '+' && s.front() != '.';
}
}  // namespace

std::string format_prediction_jsonl(const RunKey& run, const VarSet& vars, const Token& tracklet, const Token& sample,
                                    const Box& box, int num_points_with_cues) {
  std::string out = "{\"tracker\":";
  append_json_string(out, run.tracker);
  if (!run.variant.empty()) {
    out += ",\"variant\":";
    append_json_string(out, run.variant);
  }
  out += ",\"tracklet_token\":\"" + tracklet.str() + "\",\"sample_token\":\"" + sample.str() + "\",\"translation\":[";
  for (int i = 0; i < 3; ++i) {
    if (i) out += ',';
    append_number(out, box.center[i]);
  }
  out += "],\"size\":[";
  for (int i = 0; i < 3; ++i) {
    if (i) out += ',';
    append_number(out, box.wlh[i]);
  }
  out += "],\"rotation\":[";
  const auto q = to_wxyz(box.orientation);
  for (int i = 0; i < 4; ++i) {
    if (i) out += ',';
    append_number(out, q[i]);
  }
  out += ']';
  if (num_points_with_cues >= 0) out += ",\"num_points_with_cues\":" + std::to_string(num_points_with_cues);
  if (!vars.empty()) {
    out += ",\"vars\":{";
    for (std::size_t i = 0; i < vars.size(); ++i) {
      if (i) out += ',';
      append_json_string(out, vars[i].first);
      out += ':';
      if (looks_numeric(vars[i].second) || vars[i].second == "true" || vars[i].second == "false")
        out += vars[i].second;
      else
        append_json_string(out, vars[i].second);
    }
    out += '}';
  }
  out += '}';
  return out;
}

}  // namespace sot::eval

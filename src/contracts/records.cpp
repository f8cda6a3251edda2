#include "src/contracts/records.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "src/contracts/records_parse.hpp"
#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/transform.hpp"

namespace sot::contracts {

std::string label_problem(std::string_view label) {
  if (label.empty()) return "must not be empty";
  if (label.size() > kMaxLabelBytes)
    return "is " + std::to_string(label.size()) + " bytes long, the limit is " + std::to_string(kMaxLabelBytes) + ": " + quote_for_error(label);
  for (std::size_t i = 0; i < label.size(); ++i) {
    const auto c = static_cast<unsigned char>(label[i]);
    if (c < 0x20 || c == 0x7f) return "contains a control character (byte " + std::to_string(i) + "): " + quote_for_error(label);
    if (c == '"' || c == '\\' || c == '/' || c == '[' || c == ']')
      return "may not hold quotes, backslashes, '/', '[' or ']': " + quote_for_error(label);
  }
  if (label.front() == ' ' || label.back() == ' ') return "may not start or end with a space: " + quote_for_error(label);
  return "";
}

namespace detail {

std::string line_name(int line) { return "line " + std::to_string(line); }

SetBuilder::SetBuilder(std::string file, std::string default_tracker) : default_tracker_(std::move(default_tracker)) {
  set_.file = std::move(file);
  var_index_[VarSet{}] = 0;
}

int SetBuilder::run(std::string_view tracker, std::string_view variant) {
  RunKey key{tracker.empty() ? default_tracker_ : std::string(tracker), std::string(variant)};
  const auto [it, inserted] = run_index_.try_emplace(key, static_cast<int>(set_.runs.size()));
  if (inserted) set_.runs.push_back(std::move(key));
  return it->second;
}

int SetBuilder::vars(VarSet v) {
  std::sort(v.begin(), v.end());
  const auto [it, inserted] = var_index_.try_emplace(v, static_cast<int>(set_.var_sets.size()));
  if (inserted) set_.var_sets.push_back(std::move(v));
  return it->second;
}

TrackRecordSet SetBuilder::finish(std::string_view what) {
  if (set_.records.empty())
    throw InputError(set_.file, "", "no records: the file " + std::string(what) +
                                        " (a tracker that wrote nothing is not a result)");
  return std::move(set_);
}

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
    // The same rule as the ground-truth path (datasets/nuscenes/tracklets.cpp), so the table's own
    // boxes given as records are the identical boxes.
    try {
      b.orientation = box_rotation_wxyz({f.q[0], f.q[1], f.q[2], f.q[3]});
    } catch (const std::invalid_argument&) {
      throw InputError(file, where, "rotation is not a finite unit quaternion [w, x, y, z]");
    }
  }
  return b;
}

Token parse_token(std::string_view text, const std::string& file, int line, std::string_view field) {
  const auto t = Token::parse(text);
  if (!t || t->is_null())
    throw InputError(file, line_name(line), "field '" + std::string(field) + "' is not a 32-hex token: " + quote_for_error(text));
  return *t;
}

void check_label(std::string_view value, const std::string& file, int line, std::string_view field) {
  if (value.empty()) return;  // an empty tracker takes the default, an empty variant is none
  if (const std::string problem = label_problem(value); !problem.empty())
    throw InputError(file, line_name(line), "field '" + std::string(field) + "' " + problem);
}

void check_name(std::string_view value, const std::string& file, int line, std::string_view field) {
  if (value.size() > kMaxNameBytes)
    throw InputError(file, line_name(line), "field '" + std::string(field) + "' is " + std::to_string(value.size()) +
                                                " bytes long, the limit is " + std::to_string(kMaxNameBytes) + ": " +
                                                quote_for_error(value));
  for (std::size_t i = 0; i < value.size(); ++i) {
    const auto c = static_cast<unsigned char>(value[i]);
    if (c < 0x20 || c == 0x7f)
      throw InputError(file, line_name(line), "field '" + std::string(field) + "' contains a control character (byte " +
                                                  std::to_string(i) + "): " + quote_for_error(value));
  }
}

int cue_points(double value, const std::string& file, int line) {
  // Compared as doubles before any conversion: no out-of-range double -> int.
  if (!(value >= 0 && value <= static_cast<double>(kMaxCuePoints)) || value != std::floor(value))
    throw InputError(file, line_name(line),
                     "num_points_with_cues must be an integer in 0.." + std::to_string(kMaxCuePoints));
  return static_cast<int>(value);
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '\n')) s.remove_suffix(1);
  return s;
}

}  // namespace detail

TrackRecordSet read_records(const std::string& path, const std::string& default_tracker) {
  const std::string text = read_file(path);
  if (std::filesystem::path(path).extension() == ".csv") return parse_records_csv(text, path, default_tracker);
  return parse_records_jsonl(text, path, default_tracker);
}

// ---------------------------------------------------------------- writers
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

// An empty value is written quoted (""), so that it reads back as an empty value and not as an
// unset variable (an unquoted empty cell).
void append_csv_field(std::string& out, std::string_view s) {
  if (!s.empty() && s.find_first_of(",\"") == std::string_view::npos) {
    out += s;
    return;
  }
  out += '"';
  for (const char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

}  // namespace

std::string format_record_jsonl(const TrackRecordOut& r) {
  std::string out = "{\"tracker\":";
  append_json_string(out, r.run.tracker);
  if (!r.run.variant.empty()) {
    out += ",\"variant\":";
    append_json_string(out, r.run.variant);
  }
  out += ",\"tracklet_token\":\"" + r.tracklet.str() + "\",\"sample_token\":\"" + r.sample.str() + "\",\"translation\":[";
  for (int i = 0; i < 3; ++i) {
    if (i) out += ',';
    append_number(out, r.box.center[i]);
  }
  out += "],\"size\":[";
  for (int i = 0; i < 3; ++i) {
    if (i) out += ',';
    append_number(out, r.box.wlh[i]);
  }
  out += "],\"rotation\":[";
  const auto q = to_wxyz(r.box.orientation);
  for (int i = 0; i < 4; ++i) {
    if (i) out += ',';
    append_number(out, q[i]);
  }
  out += ']';
  if (r.num_points_with_cues >= 0) out += ",\"num_points_with_cues\":" + std::to_string(r.num_points_with_cues);
  if (!r.vars.empty()) {
    out += ",\"vars\":{";
    for (std::size_t i = 0; i < r.vars.size(); ++i) {
      if (i) out += ',';
      append_json_string(out, r.vars[i].first);
      out += ':';
      if (looks_numeric(r.vars[i].second) || r.vars[i].second == "true" || r.vars[i].second == "false")
        out += r.vars[i].second;
      else
        append_json_string(out, r.vars[i].second);
    }
    out += '}';
  }
  out += '}';
  return out;
}

std::string csv_header(const std::vector<std::string>& var_names) {
  std::string out = "tracker,variant,tracklet_token,sample_token,x,y,z,w,l,h,qw,qx,qy,qz,num_points_with_cues";
  for (const auto& n : var_names) {
    out += ',';
    append_csv_field(out, "var." + n);
  }
  return out;
}

std::string format_record_csv(const TrackRecordOut& r, const std::vector<std::string>& var_names) {
  std::string out;
  append_csv_field(out, r.run.tracker);
  out += ',';
  append_csv_field(out, r.run.variant);
  out += ',' + r.tracklet.str() + ',' + r.sample.str();
  const auto q = to_wxyz(r.box.orientation);
  for (double v : {r.box.center.x(), r.box.center.y(), r.box.center.z(), r.box.wlh.x(), r.box.wlh.y(), r.box.wlh.z(),
                   q[0], q[1], q[2], q[3]}) {
    out += ',';
    append_number(out, v);
  }
  out += ',';
  if (r.num_points_with_cues >= 0) out += std::to_string(r.num_points_with_cues);
  for (const auto& name : var_names) {
    out += ',';
    for (const auto& [n, v] : r.vars)
      if (n == name) append_csv_field(out, v);
  }
  for (const auto& [n, v] : r.vars)
    if (std::find(var_names.begin(), var_names.end(), n) == var_names.end())
      throw std::invalid_argument("format_record_csv: variable '" + n + "' is not a column of the header");
  return out;
}

}  // namespace sot::contracts

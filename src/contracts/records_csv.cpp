// Records as CSV (a header line naming the columns; src/contracts/README.md).
#include <charconv>
#include <cmath>
#include <map>
#include <vector>

#include "src/contracts/records.hpp"
#include "src/contracts/records_parse.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"

namespace sot::contracts {
namespace {

using namespace detail;

// Splits one CSV line; fields may be double-quoted ("" inside quotes is a quote). `quoted[i]`
// says whether field i was quoted (a quoted empty field `""` is an empty value, an unquoted empty
// cell is no value).
std::vector<std::string> split_csv(std::string_view line, const std::string& file, int line_no, std::vector<bool>& quoted_fields) {
  std::vector<std::string> out;
  quoted_fields.clear();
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
      quoted_fields.push_back(was_quoted);
      cur.clear();
      was_quoted = false;
    } else {
      cur += c;
    }
  }
  if (quoted) throw InputError(file, line_name(line_no), "unterminated quote");
  out.push_back(std::move(cur));
  quoted_fields.push_back(was_quoted);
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
    throw InputError(file, line_name(line), "column '" + column + "' is not a number: " + quote_for_error(text));
  if (!std::isfinite(v)) throw InputError(file, line_name(line), "column '" + column + "' is not finite");
  return v;
}

enum Column { kTracker, kVariant, kTracklet, kSample, kX, kY, kZ, kW, kL, kH, kQw, kQx, kQy, kQz, kYaw, kCues, kVar };
constexpr const char* kColumnNames[] = {"tracker", "variant", "tracklet_token", "sample_token", "x", "y", "z", "w", "l",
                                        "h", "qw", "qx", "qy", "qz", "yaw", "num_points_with_cues", "var"};

struct Header {
  std::vector<Column> columns;
  std::vector<std::string> var_names;  // per column (for kVar)
};

Header parse_header(const std::vector<std::string>& fields, const std::string& file, int line) {
  const std::string where = line_name(line) + " (header)";
  static const std::map<std::string, Column, std::less<>> known = {
      {"tracker", kTracker}, {"variant", kVariant}, {"tracklet_token", kTracklet}, {"sample_token", kSample},
      {"x", kX}, {"y", kY}, {"z", kZ}, {"w", kW}, {"l", kL}, {"h", kH}, {"qw", kQw}, {"qx", kQx},
      {"qy", kQy}, {"qz", kQz}, {"yaw", kYaw}, {"num_points_with_cues", kCues}};
  Header h;
  unsigned seen = 0;
  for (const auto& name : fields) {
    const std::string col(trim(name));
    Column c;
    if (col.rfind("var.", 0) == 0 && col.size() > 4) {
      c = kVar;
      check_name(std::string_view(col).substr(4), file, line, "header variable name");
      for (std::size_t i = 0; i < h.columns.size(); ++i)
        if (h.columns[i] == kVar && h.var_names[i] == col.substr(4))
          throw InputError(file, where, "column " + quote_for_error(col) + " appears twice");
    } else {
      const auto it = known.find(col);
      if (it == known.end()) throw InputError(file, where, "unknown column " + quote_for_error(col));
      c = it->second;
      if (seen & (1u << c)) throw InputError(file, where, "column '" + col + "' appears twice");
      seen |= 1u << c;
    }
    h.columns.push_back(c);
    h.var_names.push_back(c == kVar ? col.substr(4) : std::string());
  }
  for (Column need : {kTracklet, kSample, kX, kY, kZ, kW, kL, kH})
    if (!(seen & (1u << need)))
      throw InputError(file, where, "missing a required column (tracklet_token, sample_token, x, y, z, w, l, h)");
  const bool q = seen & (1u << kQw), y = seen & (1u << kYaw);
  if (q == y || (q && !((seen >> kQx) & (seen >> kQy) & (seen >> kQz) & 1u)))
    throw InputError(file, where, "give either the columns qw, qx, qy, qz or the column yaw");
  return h;
}

}  // namespace

TrackRecordSet parse_records_csv(std::string_view text, const std::string& file, const std::string& default_tracker) {
  SetBuilder builder(file, default_tracker);
  Header header;
  std::size_t pos = 0;
  int line = 0;
  bool have_header = false;
  while (pos < text.size()) {
    ++line;
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view raw = text.substr(pos, end - pos);
    pos = end + 1;
    if (trim(raw).empty()) continue;
    std::vector<bool> quoted;
    const std::vector<std::string> fields = split_csv(raw, file, line, quoted);
    if (!have_header) {
      header = parse_header(fields, file, line);
      have_header = true;
      continue;
    }
    if (fields.size() != header.columns.size())
      throw InputError(file, line_name(line), "has " + std::to_string(fields.size()) + " fields, the header has " +
                                                  std::to_string(header.columns.size()));
    TrackRecord rec;
    rec.line = line;
    BoxFields box;
    std::string tracker, variant;
    VarSet vars;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const std::string& f = fields[i];
      const Column c = header.columns[i];
      const std::string col = c == kVar ? "var." + header.var_names[i] : kColumnNames[c];
      switch (c) {
        case kTracker: check_label(f, file, line, col); tracker = f; break;
        case kVariant: check_label(f, file, line, col); variant = f; break;
        case kTracklet: rec.tracklet = parse_token(trim(f), file, line, col); break;
        case kSample: rec.sample = parse_token(trim(f), file, line, col); break;
        case kX: case kY: case kZ: box.t[c - kX] = parse_double(f, file, line, col); box.has_t = true; break;
        case kW: case kL: case kH: box.s[c - kW] = parse_double(f, file, line, col); box.has_s = true; break;
        case kQw: case kQx: case kQy: case kQz:
          box.q[c - kQw] = parse_double(f, file, line, col);
          box.has_q = true;
          break;
        case kYaw: box.yaw = parse_double(f, file, line, col); box.has_yaw = true; break;
        case kCues:
          if (!f.empty()) rec.num_points_with_cues = cue_points(parse_double(f, file, line, col), file, line);
          break;
        case kVar:
          check_name(f, file, line, col);
          if (!f.empty() || quoted[i]) vars.emplace_back(header.var_names[i], f);
          break;
      }
    }
    rec.box = make_box(box, file, line);
    rec.run = builder.run(tracker, variant);
    rec.vars = vars.empty() ? 0 : builder.vars(std::move(vars));
    builder.set().records.push_back(std::move(rec));
  }
  return builder.finish(text.empty() ? "is empty" : have_header ? "has only a header" : "has only blank lines");
}

}  // namespace sot::contracts

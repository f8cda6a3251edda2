// Records as JSON lines (one object per line; src/contracts/README.md).
#include <cstdint>

#include <simdjson.h>

#include "src/contracts/records.hpp"
#include "src/contracts/records_parse.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"

namespace sot::contracts {
namespace {

using namespace detail;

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

std::string_view label_field(simdjson::ondemand::value v, const std::string& file, int line, std::string_view field) {
  const std::string_view s = v.get_string();
  check_label(s, file, line, field);
  return s;
}

void parse_line(simdjson::ondemand::parser& parser, const char* data, std::size_t len, std::size_t capacity,
                const std::string& file, int line, SetBuilder& builder) {
  using namespace simdjson;
  ondemand::document doc = parser.iterate(data, len, capacity);
  ondemand::object obj = doc.get_object();
  TrackRecord rec;
  rec.line = line;
  BoxFields box;
  std::string tracker, variant;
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
      tracker = label_field(value, file, line, key);
    } else if (key == "variant") {
      once(1u << 7);
      variant = label_field(value, file, line, key);
    } else if (key == "num_points_with_cues") {
      once(1u << 8);
      rec.num_points_with_cues = cue_points(value.get_double(), file, line);
    } else if (key == "vars") {
      once(1u << 9);
      for (auto var : value.get_object()) {
        const std::string_view raw_name = var.unescaped_key().value();
        check_name(raw_name, file, line, "vars name");
        std::string name(raw_name);
        ondemand::value v = var.value();
        std::string text;
        switch (v.type()) {
          case ondemand::json_type::string: text = std::string(v.get_string().value()); break;
          case ondemand::json_type::number:
          case ondemand::json_type::boolean: text = std::string(trim(v.raw_json_token())); break;
          default:
            throw InputError(file, line_name(line), "vars." + name + " must be a string, number or boolean");
        }
        check_name(text, file, line, "vars." + name);
        for (const auto& [n, _] : vars)
          if (n == name) throw InputError(file, line_name(line), "vars." + name + " appears twice");
        vars.emplace_back(std::move(name), std::move(text));
      }
    } else {
      throw InputError(file, line_name(line), "unknown field " + quote_for_error(key));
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

}  // namespace

TrackRecordSet parse_records_jsonl(std::string_view text, const std::string& file, const std::string& default_tracker) {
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
        parse_line(parser, base + start, content.size(), size + simdjson::SIMDJSON_PADDING - start, file, line, builder);
      } catch (const simdjson::simdjson_error& e) {
        throw InputError(file, line_name(line), std::string("malformed JSON: ") + simdjson::error_message(e.error()));
      }
    }
    pos = end + 1;
  }
  return builder.finish(text.empty() ? "is empty" : "has only blank lines");
}

}  // namespace sot::contracts

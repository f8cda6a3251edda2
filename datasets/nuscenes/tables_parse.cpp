#include "datasets/nuscenes/tables_parse.hpp"

#include <cstdint>
#include <string_view>

#include "datasets/nuscenes/json_values.hpp"

namespace sot::nuscenes::detail {
namespace {

using json::od::value;
using json::read_bool;
using json::read_double;
using json::read_doubles;
using json::read_int;
using json::read_int64;
using json::read_string;
using json::read_token;

constexpr bool kMayBeEmpty = true;  // prev / next: "" at either end of a chain
constexpr bool kRequired = false;

// One Spec per table: field names in the order of the devkit's files, the shortest JSON text of
// each value (for min_record_bytes), the required fields and how each field is stored.
template <class Record>
struct Spec;

template <>
struct Spec<Log> {
  static constexpr const char* kTable = "log";
  static constexpr std::array<std::string_view, 5> kNames = {"token", "logfile", "vehicle", "date_captured",
                                                             "location"};
  static constexpr std::array<std::uint8_t, 5> kMinValue = {34, 2, 2, 2, 2};
  static void field(Log& r, int k, value& v) {
    switch (k) {
      case 0: r.token = read_token(v, kNames[0], kRequired); break;
      case 1: r.logfile = read_string(v, kNames[1]); break;
      case 2: r.vehicle = read_string(v, kNames[2]); break;
      case 3: r.date_captured = read_string(v, kNames[3]); break;
      case 4: r.location = read_string(v, kNames[4]); break;
    }
  }
};

template <>
struct Spec<Scene> {
  static constexpr const char* kTable = "scene";
  static constexpr std::array<std::string_view, 7> kNames = {
      "token", "log_token", "nbr_samples", "first_sample_token", "last_sample_token", "name", "description"};
  static constexpr std::array<std::uint8_t, 7> kMinValue = {34, 34, 1, 34, 34, 2, 2};
  static void field(Scene& r, int k, value& v) {
    switch (k) {
      case 0: r.token = read_token(v, kNames[0], kRequired); break;
      case 1: r.log_token = read_token(v, kNames[1], kRequired); break;
      case 2: r.nbr_samples = read_int(v, kNames[2]); break;
      case 3: r.first_sample_token = read_token(v, kNames[3], kRequired); break;
      case 4: r.last_sample_token = read_token(v, kNames[4], kRequired); break;
      case 5: r.name = read_string(v, kNames[5]); break;
      case 6: r.description = read_string(v, kNames[6]); break;
    }
  }
};

template <>
struct Spec<Sample> {
  static constexpr const char* kTable = "sample";
  static constexpr std::array<std::string_view, 5> kNames = {"token", "timestamp", "prev", "next", "scene_token"};
  static constexpr std::array<std::uint8_t, 5> kMinValue = {34, 1, 2, 2, 34};
  static void field(Sample& r, int k, value& v) {
    switch (k) {
      case 0: r.token = read_token(v, kNames[0], kRequired); break;
      case 1: r.timestamp = read_int64(v, kNames[1]); break;
      case 2: r.prev = read_token(v, kNames[2], kMayBeEmpty); break;
      case 3: r.next = read_token(v, kNames[3], kMayBeEmpty); break;
      case 4: r.scene_token = read_token(v, kNames[4], kRequired); break;
    }
  }
};

template <>
struct Spec<Sensor> {
  static constexpr const char* kTable = "sensor";
  static constexpr std::array<std::string_view, 3> kNames = {"token", "channel", "modality"};
  static constexpr std::array<std::uint8_t, 3> kMinValue = {34, 2, 2};
  static void field(Sensor& r, int k, value& v) {
    switch (k) {
      case 0: r.token = read_token(v, kNames[0], kRequired); break;
      case 1: r.channel = read_string(v, kNames[1]); break;
      case 2: r.modality = read_string(v, kNames[2]); break;
    }
  }
};

template <>
struct Spec<CalibratedSensor> {
  static constexpr const char* kTable = "calibrated_sensor";
  static constexpr std::array<std::string_view, 5> kNames = {"token", "sensor_token", "translation", "rotation",
                                                             "camera_intrinsic"};
  static constexpr std::array<std::uint8_t, 5> kMinValue = {34, 34, 7, 9, 2};
  static void field(CalibratedSensor& r, int k, value& v) {
    switch (k) {
      case 0: r.token = read_token(v, kNames[0], kRequired); break;
      case 1: r.sensor_token = read_token(v, kNames[1], kRequired); break;
      case 2: read_doubles(v, kNames[2], r.translation); break;
      case 3: read_doubles(v, kNames[3], r.rotation); break;
      case 4: r.camera_intrinsic = json::read_intrinsic(v, kNames[4]); break;
    }
  }
};

template <>
struct Spec<EgoPose> {
  static constexpr const char* kTable = "ego_pose";
  static constexpr std::array<std::string_view, 4> kNames = {"token", "timestamp", "rotation", "translation"};
  static constexpr std::array<std::uint8_t, 4> kMinValue = {34, 1, 9, 7};
  static void field(EgoPose& r, int k, value& v) {
    switch (k) {
      case 0: r.token = read_token(v, kNames[0], kRequired); break;
      case 1: r.timestamp = read_int64(v, kNames[1]); break;
      case 2: read_doubles(v, kNames[2], r.rotation); break;
      case 3: read_doubles(v, kNames[3], r.translation); break;
    }
  }
};

template <>
struct Spec<SampleData> {
  static constexpr const char* kTable = "sample_data";
  static constexpr std::array<std::string_view, 12> kNames = {
      "token",      "sample_token", "ego_pose_token", "calibrated_sensor_token", "timestamp", "fileformat",
      "is_key_frame", "height",     "width",          "filename",                "prev",      "next"};
  static constexpr std::array<std::uint8_t, 12> kMinValue = {34, 34, 34, 34, 1, 2, 4, 1, 1, 2, 2, 2};
  static void field(SampleData& r, int k, value& v) {
    switch (k) {
      case 0: r.token = read_token(v, kNames[0], kRequired); break;
      case 1: r.sample_token = read_token(v, kNames[1], kRequired); break;
      case 2: r.ego_pose_token = read_token(v, kNames[2], kRequired); break;
      case 3: r.calibrated_sensor_token = read_token(v, kNames[3], kRequired); break;
      case 4: r.timestamp = read_int64(v, kNames[4]); break;
      case 5: r.fileformat = read_string(v, kNames[5]); break;
      case 6: r.is_key_frame = read_bool(v, kNames[6]); break;
      case 7: r.height = read_int(v, kNames[7]); break;
      case 8: r.width = read_int(v, kNames[8]); break;
      case 9: r.filename = read_string(v, kNames[9]); break;
      case 10: r.prev = read_token(v, kNames[10], kMayBeEmpty); break;
      case 11: r.next = read_token(v, kNames[11], kMayBeEmpty); break;
    }
  }
};

template <>
struct Spec<Category> {
  static constexpr const char* kTable = "category";
  static constexpr std::array<std::string_view, 4> kNames = {"token", "name", "description", "index"};
  static constexpr std::array<std::uint8_t, 4> kMinValue = {34, 2, 2, 0};  // "index" is optional
  static void field(Category& r, int k, value& v) {
    switch (k) {
      case 0: r.token = read_token(v, kNames[0], kRequired); break;
      case 1: r.name = read_string(v, kNames[1]); break;
      case 2: r.description = read_string(v, kNames[2]); break;
      case 3: r.index = read_int(v, kNames[3]); break;
    }
  }
};

template <>
struct Spec<Attribute> {
  static constexpr const char* kTable = "attribute";
  static constexpr std::array<std::string_view, 3> kNames = {"token", "name", "description"};
  static constexpr std::array<std::uint8_t, 3> kMinValue = {34, 2, 2};
  static void field(Attribute& r, int k, value& v) {
    switch (k) {
      case 0: r.token = read_token(v, kNames[0], kRequired); break;
      case 1: r.name = read_string(v, kNames[1]); break;
      case 2: r.description = read_string(v, kNames[2]); break;
    }
  }
};

template <>
struct Spec<Visibility> {
  static constexpr const char* kTable = "visibility";
  static constexpr std::array<std::string_view, 3> kNames = {"description", "token", "level"};
  static constexpr std::array<std::uint8_t, 3> kMinValue = {2, 3, 2};
  static void field(Visibility& r, int k, value& v) {
    switch (k) {
      case 0: r.description = read_string(v, kNames[0]); break;
      case 1:
        r.token = read_string(v, kNames[1]);
        if (r.token.empty()) json::fail(kNames[1], "empty token");
        break;
      case 2: r.level = read_string(v, kNames[2]); break;
    }
  }
};

template <>
struct Spec<Instance> {
  static constexpr const char* kTable = "instance";
  static constexpr std::array<std::string_view, 5> kNames = {"token", "category_token", "nbr_annotations",
                                                             "first_annotation_token", "last_annotation_token"};
  static constexpr std::array<std::uint8_t, 5> kMinValue = {34, 34, 1, 34, 34};
  static void field(Instance& r, int k, value& v) {
    switch (k) {
      case 0: r.token = read_token(v, kNames[0], kRequired); break;
      case 1: r.category_token = read_token(v, kNames[1], kRequired); break;
      case 2: r.nbr_annotations = read_int(v, kNames[2]); break;
      case 3: r.first_annotation_token = read_token(v, kNames[3], kRequired); break;
      case 4: r.last_annotation_token = read_token(v, kNames[4], kRequired); break;
    }
  }
};

template <>
struct Spec<SampleAnnotation> {
  static constexpr const char* kTable = "sample_annotation";
  static constexpr std::array<std::string_view, 12> kNames = {
      "token",       "sample_token", "instance_token", "visibility_token", "attribute_tokens", "translation",
      "size",        "rotation",     "prev",           "next",             "num_lidar_pts",    "num_radar_pts"};
  static constexpr std::array<std::uint8_t, 12> kMinValue = {34, 34, 34, 2, 2, 7, 7, 9, 2, 2, 1, 1};
  static void field(SampleAnnotation& r, int k, value& v) {
    switch (k) {
      case 0: r.token = read_token(v, kNames[0], kRequired); break;
      case 1: r.sample_token = read_token(v, kNames[1], kRequired); break;
      case 2: r.instance_token = read_token(v, kNames[2], kRequired); break;
      case 3: r.visibility_token = read_string(v, kNames[3]); break;
      case 4: r.attribute_tokens = json::read_token_list(v, kNames[4]); break;
      case 5: read_doubles(v, kNames[5], r.translation); break;
      case 6: read_doubles(v, kNames[6], r.size); break;
      case 7: read_doubles(v, kNames[7], r.rotation); break;
      case 8: r.prev = read_token(v, kNames[8], kMayBeEmpty); break;
      case 9: r.next = read_token(v, kNames[9], kMayBeEmpty); break;
      case 10: r.num_lidar_pts = read_int(v, kNames[10]); break;
      case 11: r.num_radar_pts = read_int(v, kNames[11]); break;
    }
  }
};

/// Every field is required except those whose shortest text is 0 (category.index).
template <class Record>
constexpr std::uint32_t required_mask() {
  std::uint32_t mask = 0;
  for (std::size_t k = 0; k < Spec<Record>::kNames.size(); ++k) {
    if (Spec<Record>::kMinValue[k] > 0) mask |= 1u << k;
  }
  return mask;
}

template <class Record>
void parse_record(json::od::object& object, Record& record) {
  static const json::FieldNames<Spec<Record>::kNames.size()> names(Spec<Record>::kNames);
  json::FieldMatcher matcher(names);
  json::for_each_field(object, matcher, [&](int k, value& v) { Spec<Record>::field(record, k, v); });
  matcher.require(required_mask<Record>());
}

std::string describe(simdjson::error_code code) {
  switch (code) {
    case simdjson::UTF8_ERROR:
      return "malformed JSON (invalid UTF-8)";
    case simdjson::UNESCAPED_CHARS:
      return "malformed JSON (control character inside a string)";
    default:
      return "malformed JSON";
  }
}

}  // namespace

std::string RecordError::where() const {
  std::string w = token.empty() ? "record " + std::to_string(record) : "token " + token;
  if (!field.empty()) w += ": field \"" + field + "\"";
  return w;
}

struct ChunkParser::Impl {
  json::od::parser parser;

  // The record's token when the record failed before its "token" field was read.
  template <class Record>
  std::string find_token(std::string_view text) {
    const simdjson::padded_string padded(text);
    json::od::document doc;
    json::od::object object;
    if (parser.iterate(padded).get(doc) || doc.get_object().get(object)) return "";
    std::string_view token;
    if (object.find_field_unordered(Spec<Record>::kNames[Spec<Record>::kNames[0] == "token" ? 0 : 1])
            .get_string()
            .get(token)) {
      return "";
    }
    if constexpr (std::is_same_v<Record, Visibility>) {
      return std::string(token);
    } else {
      const auto t = json::parse_token(token);
      return t && !t->is_null() ? t->str() : "";
    }
  }

  // Slow path after a failure: each record on its own, to name the first bad one exactly.
  template <class Record>
  std::optional<RecordError> parse_each(const json::RecordChunk& chunk, Record* out) {
    for (std::size_t k = 0; k < chunk.count(); ++k) {
      const simdjson::padded_string padded(chunk.record(k));
      Record record;
      try {
        json::od::document doc;
        json::od::object object;
        if (const auto code = parser.iterate(padded).get(doc)) json::fail("", describe(code));
        if (const auto code = doc.get_object().get(object)) json::fail("", describe(code));
        parse_record(object, record);
      } catch (const json::FieldError& e) {
        std::string token = token_text(record);
        if (token.empty()) token = find_token<Record>(chunk.record(k));
        return RecordError{chunk.first_record + static_cast<std::int64_t>(k), token, e.field, e.problem};
      }
      out[k] = std::move(record);
    }
    return RecordError{chunk.first_record, "", "", "malformed JSON"};  // failed only as a whole
  }

  template <class Record>
  std::optional<RecordError> parse(const json::RecordChunk& chunk, Record* out) {
    if (chunk.count() == 0) return std::nullopt;
    const simdjson::padded_string_view text(chunk.data.get() + chunk.begin, chunk.end - chunk.begin,
                                            chunk.capacity - chunk.begin);
    json::od::document doc;
    json::od::array array;
    if (parser.iterate(text).get(doc) || doc.get_array().get(array)) return parse_each(chunk, out);
    std::size_t k = 0;
    try {
      for (auto element : array) {
        json::od::object object;
        if (k == chunk.count() || element.get_object().get(object)) return parse_each(chunk, out);
        parse_record(object, out[k++]);
      }
    } catch (const json::FieldError&) {
      return parse_each(chunk, out);
    }
    if (k != chunk.count()) return parse_each(chunk, out);
    return std::nullopt;
  }
};

ChunkParser::ChunkParser() : impl_(new Impl) {}
ChunkParser::~ChunkParser() { delete impl_; }

template <class Record>
std::optional<RecordError> ChunkParser::parse(const json::RecordChunk& chunk, Record* out) {
  return impl_->parse(chunk, out);
}

template <class Record>
std::size_t min_record_bytes() {
  std::size_t bytes = 3;  // braces and the separator
  for (std::size_t k = 0; k < Spec<Record>::kNames.size(); ++k) {
    if (Spec<Record>::kMinValue[k] == 0) continue;
    bytes += Spec<Record>::kNames[k].size() + 3 + Spec<Record>::kMinValue[k] + 1;  // "key":value,
  }
  return bytes - 1;
}

template <class Record>
const char* table_name() {
  return Spec<Record>::kTable;
}

#define SOT_NUSCENES_TABLE(Record)                                                                     \
  template std::optional<RecordError> ChunkParser::parse<Record>(const json::RecordChunk&, Record*);             \
  template std::size_t min_record_bytes<Record>();                                                     \
  template const char* table_name<Record>();
SOT_NUSCENES_TABLE(Log)
SOT_NUSCENES_TABLE(Scene)
SOT_NUSCENES_TABLE(Sample)
SOT_NUSCENES_TABLE(Sensor)
SOT_NUSCENES_TABLE(CalibratedSensor)
SOT_NUSCENES_TABLE(EgoPose)
SOT_NUSCENES_TABLE(SampleData)
SOT_NUSCENES_TABLE(Category)
SOT_NUSCENES_TABLE(Attribute)
SOT_NUSCENES_TABLE(Visibility)
SOT_NUSCENES_TABLE(Instance)
SOT_NUSCENES_TABLE(SampleAnnotation)
#undef SOT_NUSCENES_TABLE

}  // namespace sot::nuscenes::detail

#include "datasets/nuscenes/json_writer.hpp"

#include <utility>

namespace sot::nuscenes::json {

TableWriter::TableWriter(std::string path) : out_(std::move(path)), buf_(new char[kBuffer]) {}

void TableWriter::write_out(const char* data, std::size_t n) { out_.write(std::string_view(data, n)); }

void TableWriter::flush() {
  write_out(buf_.get(), pos_);
  pos_ = 0;
}

void TableWriter::string(std::string_view s) {
  bool plain = true;
  for (const char c : s) plain &= static_cast<unsigned char>(c) >= 0x20 && c != '"' && c != '\\';
  if (plain && s.size() + 2 <= kBuffer / 4) {
    reserve(s.size() + 2);
    put('"');
    put(s);
    put('"');
    return;
  }
  raw("\"");
  static constexpr char kDigits[] = "0123456789abcdef";
  for (const char c : s) {
    reserve(6);
    const auto u = static_cast<unsigned char>(c);
    switch (c) {
      case '"': put("\\\""); break;
      case '\\': put("\\\\"); break;
      case '\n': put("\\n"); break;
      case '\r': put("\\r"); break;
      case '\t': put("\\t"); break;
      case '\b': put("\\b"); break;
      case '\f': put("\\f"); break;
      default:
        if (u < 0x20) {
          put("\\u00");
          put(kDigits[u >> 4]);
          put(kDigits[u & 0xF]);
        } else {
          put(c);
        }
    }
  }
  raw("\"");
}

void TableWriter::commit() {
  flush();
  out_.commit();
}

}  // namespace sot::nuscenes::json

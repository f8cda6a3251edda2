#include "src/core/error_text.hpp"

namespace sot {

std::string quote_for_error(std::string_view value, std::size_t max_bytes) {
  static constexpr char kHex[] = "0123456789abcdef";
  const bool cut = value.size() > max_bytes;
  std::size_t keep = cut ? max_bytes : value.size();
  // Never cut inside a UTF-8 sequence (continuation bytes are 10xxxxxx).
  while (cut && keep > 0 && (static_cast<unsigned char>(value[keep]) & 0xC0) == 0x80) --keep;
  const std::string_view shown = value.substr(0, keep);
  std::string out = "\"";
  for (const char ch : shown) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c == '\r') out += "\\r";
    else if (c == '\\') out += "\\\\";
    else if (c == '"') out += "\\\"";
    else if (c < 0x20 || c == 0x7f) {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xf];
    } else {
      out += ch;  // printable ASCII and UTF-8 bytes
    }
  }
  out += "\"";
  if (cut) out.insert(out.size() - 1, "...").append(" (" + std::to_string(value.size()) + " bytes)");
  return out;
}

}  // namespace sot

#include "src/core/error_text.hpp"

namespace sot {
namespace {

// Length of the well-formed UTF-8 sequence starting at s[i] (Unicode table 3-7: no overlong
// forms, no surrogates, nothing above U+10FFFF), 0 when the bytes there are not one.
std::size_t utf8_sequence_length(std::string_view s, std::size_t i) {
  const auto at = [&](std::size_t k) { return i + k < s.size() ? static_cast<unsigned char>(s[i + k]) : 0u; };
  const unsigned lead = at(0);
  std::size_t n = 0;
  unsigned lo = 0x80, hi = 0xBF;  // range of the second byte
  if (lead >= 0xC2 && lead <= 0xDF) n = 2;
  else if (lead >= 0xE0 && lead <= 0xEF) n = 3, lo = lead == 0xE0 ? 0xA0 : 0x80, hi = lead == 0xED ? 0x9F : 0xBF;
  else if (lead >= 0xF0 && lead <= 0xF4) n = 4, lo = lead == 0xF0 ? 0x90 : 0x80, hi = lead == 0xF4 ? 0x8F : 0xBF;
  else return 0;
  if (at(1) < lo || at(1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (at(k) < 0x80 || at(k) > 0xBF) return 0;
  return n;
}

}  // namespace

std::string quote_for_error(std::string_view value, std::size_t max_bytes) {
  static constexpr char kHex[] = "0123456789abcdef";
  const bool cut = value.size() > max_bytes;
  std::size_t keep = cut ? max_bytes : value.size();
  // Never cut inside a UTF-8 sequence (continuation bytes are 10xxxxxx; a lead byte is at most
  // 3 bytes back, anything else is not UTF-8 and is cut where it is).
  if (cut) {
    std::size_t lead = keep;
    while (lead > 0 && keep - lead < 3 && (static_cast<unsigned char>(value[lead]) & 0xC0) == 0x80) --lead;
    if (lead < keep && static_cast<unsigned char>(value[lead]) >= 0xC0) keep = lead;
  }
  const std::string_view shown = value.substr(0, keep);
  std::string out = "\"";
  const auto hex = [&](unsigned char c) {
    out += "\\x";
    out += kHex[c >> 4];
    out += kHex[c & 0xf];
  };
  for (std::size_t i = 0; i < shown.size(); ++i) {
    const auto c = static_cast<unsigned char>(shown[i]);
    if (c >= 0x80) {
      const std::size_t n = utf8_sequence_length(shown, i);
      if (n == 0) {
        hex(c);  // not UTF-8 (a binary header): escaped, so the message stays text
      } else {
        out.append(shown.substr(i, n));
        i += n - 1;
      }
    } else if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c == '\r') out += "\\r";
    else if (c == '\\') out += "\\\\";
    else if (c == '"') out += "\\\"";
    else if (c < 0x20 || c == 0x7f) hex(c);
    else out += static_cast<char>(c);  // printable ASCII
  }
  out += "\"";
  if (cut) out.insert(out.size() - 1, "...").append(" (" + std::to_string(value.size()) + " bytes)");
  return out;
}

}  // namespace sot

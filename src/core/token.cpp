#include "src/core/token.hpp"

#include "src/core/splitmix.hpp"

namespace sot {
namespace {
int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
std::uint64_t mix64(std::uint64_t x) { return splitmix64(x); }
}  // namespace

std::optional<Token> Token::parse(std::string_view text) {
  if (text.empty()) return Token::null();
  if (text.size() != 32) return std::nullopt;
  Token t;
  for (int i = 0; i < 32; ++i) {
    const int v = hex_value(text[i]);
    if (v < 0) return std::nullopt;
    std::uint64_t& half = i < 16 ? t.hi : t.lo;
    half = (half << 4) | static_cast<std::uint64_t>(v);
  }
  if (t.is_null()) return std::nullopt;
  return t;
}

std::string Token::str() const {
  if (is_null()) return {};
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s(32, '0');
  for (int i = 0; i < 16; ++i) {
    s[i] = kDigits[(hi >> (60 - 4 * i)) & 0xF];
    s[16 + i] = kDigits[(lo >> (60 - 4 * i)) & 0xF];
  }
  return s;
}

Token make_token(std::string_view space, std::uint64_t index) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the namespace
  for (unsigned char c : space) h = (h ^ c) * 1099511628211ull;
  Token t{mix64(h ^ mix64(index)), mix64(h + 0x632BE59BD9B4E019ull * (index + 1))};
  if (t.is_null()) t.lo = 1;
  return t;
}

}  // namespace sot

#pragma once
// Fast conversion between 32-hex-digit token text and sot::Token, eight digits per step
// (SWAR). Same rules as Token::parse / Token::str: either case in, lowercase out, "" <-> null,
// the all-zero token is rejected. The table reader and writer spend much of their time here.
#include <cstdint>
#include <cstring>
#include <optional>
#include <string_view>

#include "src/core/token.hpp"

namespace sot::nuscenes::json {

namespace detail {

/// Eight hex digits at p (p[0] most significant) -> value; false if any is not a hex digit.
inline bool parse_hex8(const char* p, std::uint32_t& out) {
  constexpr std::uint64_t kOnes = 0x0101010101010101ull;
  constexpr std::uint64_t kHigh = 0x8080808080808080ull;
  std::uint64_t x;
  std::memcpy(&x, p, 8);  // byte i = character i (little-endian load)
  if (x & kHigh) return false;
  // For bytes below 0x80, adding (0x80 - lo) sets the top bit iff byte >= lo (no carries).
  const std::uint64_t folded = x | (0x20 * kOnes);  // 'A'-'F' -> 'a'-'f'
  const std::uint64_t digit = (x + (0x80 - '0') * kOnes) & ~(x + (0x7F - '9') * kOnes);
  const std::uint64_t alpha = (folded + (0x80 - 'a') * kOnes) & ~(folded + (0x7F - 'f') * kOnes);
  if (((digit | alpha) & kHigh) != kHigh) return false;
  // Nibble value: low four bits, plus 9 for letters (bit 6 set).
  std::uint64_t v = (x & (0x0F * kOnes)) + 9 * ((x >> 6) & kOnes);
  v = ((v & 0x000F000F000F000Full) << 4) | ((v >> 8) & 0x000F000F000F000Full);  // byte pairs
  v = (v | (v >> 8)) & 0x0000FFFF0000FFFFull;
  v = (v | (v >> 16)) & 0xFFFFFFFFull;  // bytes in text order, first digit pair lowest
  out = __builtin_bswap32(static_cast<std::uint32_t>(v));
  return true;
}

inline std::uint64_t parse_hex16(const char* p, bool& ok) {
  std::uint32_t a = 0, b = 0;
  ok = parse_hex8(p, a) && parse_hex8(p + 8, b);
  return (std::uint64_t{a} << 32) | b;
}

inline void format_hex16(std::uint64_t v, char* out) {
  static constexpr char kDigits[] = "0123456789abcdef";
  for (int i = 15; i >= 0; --i, v >>= 4) out[i] = kDigits[v & 0xF];
}

}  // namespace detail

/// Parses token text; nullopt unless it is "" (null) or 32 hex digits (not all zero).
inline std::optional<Token> parse_token(std::string_view text) {
  if (text.empty()) return Token::null();
  if (text.size() != 32) return std::nullopt;
  bool ok_hi = false, ok_lo = false;
  Token t;
  t.hi = detail::parse_hex16(text.data(), ok_hi);
  t.lo = detail::parse_hex16(text.data() + 16, ok_lo);
  if (!ok_hi || !ok_lo || t.is_null()) return std::nullopt;
  return t;
}

/// Writes the 32 lowercase hex digits of a non-null token to out[0, 32).
inline void format_token(const Token& t, char* out) {
  detail::format_hex16(t.hi, out);
  detail::format_hex16(t.lo, out + 16);
}

}  // namespace sot::nuscenes::json

#pragma once
// nuScenes tokens: 32 lowercase hex digits, stored as a 128-bit key instead of a string.
#include <compare>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace sot {

struct Token {
  std::uint64_t hi = 0;
  std::uint64_t lo = 0;

  /// The empty token ("" in the tables: no prev/next). All-zero is reserved for it.
  static constexpr Token null() { return {}; }
  bool is_null() const { return hi == 0 && lo == 0; }

  /// Parses 32 hex digits (either case); "" gives null(). nullopt for anything else,
  /// including the reserved all-zero token.
  static std::optional<Token> parse(std::string_view text);
  /// 32 lowercase hex digits, or "" for null.
  std::string str() const;

  friend constexpr auto operator<=>(const Token&, const Token&) = default;
};

struct TokenHash {
  std::size_t operator()(const Token& t) const noexcept {
    // splitmix-style mix of both halves; tokens are already random, this guards crafted ones.
    std::uint64_t x = t.hi ^ (t.lo * 0x9E3779B97F4A7C15ull);
    x ^= x >> 31;
    x *= 0xBF58476D1CE4E5B9ull;
    x ^= x >> 29;
    return static_cast<std::size_t>(x);
  }
};

/// Deterministic token from a namespace string and an integer (for generated records):
/// a 128-bit hash, never null.
Token make_token(std::string_view space, std::uint64_t index);

}  // namespace sot

#pragma once
// A 128-bit content hash (two multiply-rotate lanes over 8-byte little-endian words, the byte
// count mixed in at the end, finalised with splitmix64), the key of the cue cache. Not cryptographic: it tells changed inputs
// apart, it does not resist someone forging a collision.
#include <cstdint>
#include <string>
#include <string_view>

#include <Eigen/Core>

namespace sot {

struct Hash128 {
  std::uint64_t lo = 0, hi = 0;
  /// 32 lowercase hex digits, hi first.
  std::string hex() const;
  friend bool operator==(const Hash128&, const Hash128&) = default;
};

class ContentHash {
 public:
  /// Bytes, as given (no length prefix: use add_string for variable-length fields).
  ContentHash& add_bytes(std::string_view bytes);
  /// A length-prefixed string, so "ab" + "c" and "a" + "bc" differ.
  ContentHash& add_string(std::string_view text);
  ContentHash& add_u64(std::uint64_t v);
  ContentHash& add_double(double v);
  /// Every coefficient of a dense matrix, column-major, with its dimensions.
  ContentHash& add_matrix(const Eigen::Ref<const Eigen::MatrixXd>& m);
  ContentHash& add_hash(const Hash128& h) { return add_u64(h.lo).add_u64(h.hi); }
  Hash128 digest() const;

 private:
  void word(std::uint64_t w);
  std::uint64_t a_ = 0x243F6A8885A308D3ull, b_ = 0x13198A2E03707344ull;  // pi's digits
  std::uint64_t pending_ = 0, bytes_ = 0;
  int pending_bytes_ = 0;
};

}  // namespace sot

#include "src/core/content_hash.hpp"

#include <bit>
#include <cstdio>
#include <cstring>

#include "src/core/splitmix.hpp"

namespace sot {

std::string Hash128::hex() const {
  char text[33];
  std::snprintf(text, sizeof text, "%016llx%016llx", static_cast<unsigned long long>(hi), static_cast<unsigned long long>(lo));
  return text;
}

// Per word, two independent multiply-rotate lanes (each step a bijection of the lane for a fixed
// word, so a changed word always changes both lanes); splitmix64 finalises them in digest().
void ContentHash::word(std::uint64_t w) {
  a_ = std::rotl((a_ ^ w) * 0x9E3779B97F4A7C15ull, 31);
  b_ = std::rotl((b_ + w) * 0xC2B2AE3D27D4EB4Full, 27) ^ w;
}

static_assert(std::endian::native == std::endian::little, "the cache key reads bytes as little-endian words");

ContentHash& ContentHash::add_bytes(std::string_view bytes) {
  std::size_t i = 0;
  if (pending_bytes_ == 0)  // whole words straight through
    for (; i + 8 <= bytes.size(); i += 8) {
      std::uint64_t w;
      std::memcpy(&w, bytes.data() + i, 8);
      word(w);
    }
  for (const char ch : bytes.substr(i)) {
    pending_ |= static_cast<std::uint64_t>(static_cast<unsigned char>(ch)) << (8 * pending_bytes_);
    if (++pending_bytes_ == 8) {
      word(pending_);
      pending_ = 0;
      pending_bytes_ = 0;
    }
  }
  bytes_ += bytes.size();
  return *this;
}

ContentHash& ContentHash::add_string(std::string_view text) { return add_u64(text.size()).add_bytes(text); }

ContentHash& ContentHash::add_u64(std::uint64_t v) {
  if (pending_bytes_ == 0) {
    word(v);
    bytes_ += 8;
    return *this;
  }
  char b[8];
  for (int i = 0; i < 8; ++i) b[i] = static_cast<char>((v >> (8 * i)) & 0xFF);
  return add_bytes(std::string_view(b, 8));
}

ContentHash& ContentHash::add_double(double v) { return add_u64(std::bit_cast<std::uint64_t>(v)); }

ContentHash& ContentHash::add_matrix(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  add_u64(static_cast<std::uint64_t>(m.rows())).add_u64(static_cast<std::uint64_t>(m.cols()));
  for (Eigen::Index c = 0; c < m.cols(); ++c)
    for (Eigen::Index r = 0; r < m.rows(); ++r) add_double(m(r, c));
  return *this;
}

Hash128 ContentHash::digest() const {
  ContentHash h = *this;
  // Pad the last partial word with a marker byte, then mix in the byte count.
  h.pending_ |= std::uint64_t{0x80} << (8 * h.pending_bytes_ % 64);
  h.word(h.pending_);
  h.word(bytes_);
  return {splitmix64(h.a_ ^ std::rotl(h.b_, 17)), splitmix64(h.b_ ^ h.a_)};
}

}  // namespace sot

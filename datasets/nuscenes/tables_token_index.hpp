#pragma once
// Token -> record index of one table: a flat open-addressing hash table of 8-byte slots
// (32-bit hash fingerprint, 32-bit index), load <= 2/3, linear probing; the token itself is
// checked against the table's records. About 12 bytes per record instead of the ~60 of an
// std::unordered_map node, and one or two cache misses per lookup.
#include <algorithm>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "datasets/nuscenes/records.hpp"

namespace sot::nuscenes::detail {

inline std::uint64_t token_hash(const Token& t) {
  std::uint64_t x = t.hi ^ (t.lo * 0x9E3779B97F4A7C15ull);
  x ^= x >> 31;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 29;
  x *= 0x94D049BB133111EBull;
  return x ^ (x >> 32);
}

template <class Record>
class TokenIndex {
 public:
  using RecordType = Record;

  /// Indexes records by token in file order. A token seen twice is reported by duplicate().
  explicit TokenIndex(const std::vector<Record>& records) : records_(&records) {
    std::size_t capacity = 16;
    while (capacity * 2 < records.size() * 3) capacity *= 2;
    slots_.assign(capacity, 0);
    mask_ = capacity - 1;
    constexpr std::size_t kBatch = 16;
    std::uint64_t hashes[kBatch];
    for (std::size_t begin = 0; begin < records.size(); begin += kBatch) {
      const std::size_t n = std::min(kBatch, records.size() - begin);
      for (std::size_t k = 0; k < n; ++k) {
        hashes[k] = token_hash(records[begin + k].token);
        __builtin_prefetch(&slots_[hashes[k] & mask_], 1);
      }
      for (std::size_t k = 0; k < n; ++k) {
        if (!insert(hashes[k], static_cast<Index>(begin + k))) return;
      }
    }
  }

  /// The first repeated token: (index of its first record, index of the repeat).
  const std::optional<std::pair<Index, Index>>& duplicate() const { return duplicate_; }

  /// Index of the record with token t (not null), or kNone.
  Index find(const Token& t) const { return find_hashed(t, token_hash(t)); }

  /// True if record `hint` (any index, or kNone) has token t: links often point to a neighbour
  /// or to the same position of another table, which is cheaper to try than the hash table.
  bool is_at(const Token& t, Index hint) const {
    const std::vector<Record>& records = *records_;
    return hint >= 0 && static_cast<std::size_t>(hint) < records.size() &&
           records[static_cast<std::size_t>(hint)].token == t;
  }

  // Batched lookups hide memory latency: prefetch_slot(h) for a batch, then
  // prefetch_record(h) for the batch, then find_hashed for the batch.
  void prefetch_slot(std::uint64_t h) const { __builtin_prefetch(&slots_[h & mask_]); }
  void prefetch_record(std::uint64_t h) const {
    const std::uint64_t slot = slots_[h & mask_];
    if (slot != 0) __builtin_prefetch(&(*records_)[static_cast<std::uint32_t>(slot) - 1].token);
  }

  /// find() with the token's precomputed token_hash.
  Index find_hashed(const Token& t, std::uint64_t h) const {
    const std::vector<Record>& records = *records_;
    const std::uint32_t fingerprint = static_cast<std::uint32_t>(h >> 32);
    for (std::uint64_t pos = h & mask_;; pos = (pos + 1) & mask_) {
      const std::uint64_t slot = slots_[pos];
      if (slot == 0) return kNone;
      if (static_cast<std::uint32_t>(slot >> 32) == fingerprint) {
        const auto i = static_cast<Index>(static_cast<std::uint32_t>(slot) - 1);
        if (records[static_cast<std::size_t>(i)].token == t) return i;
      }
    }
  }

 private:
  bool insert(std::uint64_t h, Index i) {
    const std::vector<Record>& records = *records_;
    const Token& t = records[static_cast<std::size_t>(i)].token;
    const std::uint32_t fingerprint = static_cast<std::uint32_t>(h >> 32);
    for (std::uint64_t pos = h & mask_;; pos = (pos + 1) & mask_) {
      const std::uint64_t slot = slots_[pos];
      if (slot == 0) {
        slots_[pos] = (std::uint64_t{fingerprint} << 32) | (static_cast<std::uint32_t>(i) + 1);
        return true;
      }
      if (static_cast<std::uint32_t>(slot >> 32) == fingerprint) {
        const auto j = static_cast<Index>(static_cast<std::uint32_t>(slot) - 1);
        if (records[static_cast<std::size_t>(j)].token == t) {
          duplicate_ = std::make_pair(j, i);
          return false;
        }
      }
    }
  }

  const std::vector<Record>* records_;
  std::vector<std::uint64_t> slots_;
  std::uint64_t mask_ = 0;
  std::optional<std::pair<Index, Index>> duplicate_;
};

}  // namespace sot::nuscenes::detail

// The one cache module (src/core/cache.hpp, content_hash.hpp): the content hash tells inputs apart,
// and the entry codec both caches use gives back exactly its payload, or nothing for any damage.
#include <gtest/gtest.h>

#include <string>

#include "src/core/cache.hpp"
#include "src/core/content_hash.hpp"

namespace {

using namespace sot;

TEST(ContentHash, TellsInputsApart) {
  const auto h = [](auto&& fill) {
    ContentHash c;
    fill(c);
    return c.digest();
  };
  const auto ab_c = h([](ContentHash& c) { c.add_string("ab").add_string("c"); });
  EXPECT_NE(ab_c, h([](ContentHash& c) { c.add_string("a").add_string("bc"); }));
  EXPECT_EQ(ab_c, h([](ContentHash& c) { c.add_string("ab").add_string("c"); }));
  // Word-aligned and unaligned feeding of the same bytes give one hash; one changed bit another.
  const std::string bytes = "0123456789abcdefghijklmnopqrstuvwxyz";
  const auto whole = h([&](ContentHash& c) { c.add_bytes(bytes); });
  EXPECT_EQ(whole, h([&](ContentHash& c) { c.add_bytes(bytes.substr(0, 3)).add_bytes(bytes.substr(3)); }));
  std::string flipped = bytes;
  flipped[20] ^= 1;
  EXPECT_NE(whole, h([&](ContentHash& c) { c.add_bytes(flipped); }));
  EXPECT_NE(h([](ContentHash& c) { c.add_bytes(std::string(7, '\0')); }), h([](ContentHash& c) { c.add_bytes(std::string(8, '\0')); }));
  EXPECT_NE(h([](ContentHash& c) { c.add_double(0.0); }), h([](ContentHash& c) { c.add_double(-0.0); }));
  EXPECT_EQ(whole.hex().size(), 32u);
}

TEST(CacheEntry, RoundTripsAndRejectsEveryDamage) {
  const CacheMagic magic = {'S', 'O', 'T', 'T', 'E', 'S', 'T', '!'};
  const Hash128 key = ContentHash().add_string("key").digest();
  const std::string payload = std::string("payload with \0 bytes", 21);
  const std::string entry = encode_cache_entry(magic, 3, key, payload);
  ASSERT_EQ(entry.size(), kCacheEntryHeaderBytes + payload.size());
  const auto back = decode_cache_entry(entry, magic, 3, key);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(*back, payload);
  EXPECT_TRUE(decode_cache_entry(encode_cache_entry(magic, 3, key, ""), magic, 3, key).has_value());
  const CacheMagic other = {'S', 'O', 'T', 'T', 'E', 'S', 'T', '?'};
  EXPECT_FALSE(decode_cache_entry(entry, other, 3, key));                                   // another cache's file
  EXPECT_FALSE(decode_cache_entry(entry, magic, 4, key));                                   // another format
  EXPECT_FALSE(decode_cache_entry(entry, magic, 3, ContentHash().add_string("k2").digest()));  // another key
  for (std::size_t n = 0; n < entry.size(); ++n)                                            // truncated anywhere
    EXPECT_FALSE(decode_cache_entry(entry.substr(0, n), magic, 3, key)) << n;
  EXPECT_FALSE(decode_cache_entry(entry + "x", magic, 3, key));                              // bytes appended
  for (std::size_t i = 0; i < entry.size(); ++i) {                                          // any flipped bit
    std::string damaged = entry;
    damaged[i] = static_cast<char>(damaged[i] ^ 0x10);
    EXPECT_FALSE(decode_cache_entry(damaged, magic, 3, key)) << i;
  }
}

}  // namespace

// The one cache module (src/core/cache.hpp, content_hash.hpp): the content hash tells inputs apart,
// the entry codec both caches use gives back exactly its payload, or nothing for any damage, and a
// cache folder's entries of other programs are counted and pruned, nothing else.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "src/core/cache.hpp"
#include "src/core/content_hash.hpp"
#include "src/core/error.hpp"
#include "src/core/program_identity.hpp"
#include "tests/support/scratch_dir.hpp"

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

TEST(CacheFolder, PruneRemovesOtherProgramsEntriesOnly) {
  namespace fs = std::filesystem;
  const sot::testing::ScratchDir dir("cache-prune");
  const fs::path root = dir.path() / "c";
  const auto put = [](const fs::path& file, std::size_t bytes) {
    fs::create_directories(file.parent_path());
    std::ofstream(file) << std::string(bytes, 'x');
  };
  const fs::path mine = program_cache_part(root.string());
  EXPECT_EQ(mine.parent_path(), root);
  EXPECT_EQ(mine.filename().string(), program_identity().hex());
  put(mine / "a.cues", 10);
  put(mine / "ab" / "t-1.track", 20);
  const std::string other = std::string(32, '0');
  put(root / other / "b.cues", 100);
  put(root / other / "cd" / "t-2.track", 200);
  put(root / other / "cd" / "t-3.track.tmp.4242", 7);  // a killed writer's temporary file
  put(root / "loose.cues", 1000);                        // an entry outside any program's part
  put(root / "ef" / "t-4.track", 2000);
  put(root / "notes.txt", 5);                            // a user's files stay, and their folders
  put(root / other / "keep" / "mine.txt", 5);
  const CacheUse before = cache_use(root.string());
  EXPECT_EQ(before.entries, 2u);
  EXPECT_EQ(before.bytes, 30u);
  EXPECT_EQ(before.other_entries, 5u);
  EXPECT_EQ(before.other_bytes, 3307u);
  const CacheUse pruned = prune_cache(root.string());
  EXPECT_EQ(pruned.other_entries, 5u);
  EXPECT_EQ(pruned.other_bytes, 3307u);
  EXPECT_EQ(pruned.entries, 2u);
  EXPECT_TRUE(fs::exists(mine / "a.cues"));
  EXPECT_TRUE(fs::exists(mine / "ab" / "t-1.track"));
  EXPECT_TRUE(fs::exists(root / "notes.txt"));
  EXPECT_TRUE(fs::exists(root / other / "keep" / "mine.txt"));
  EXPECT_FALSE(fs::exists(root / other / "cd"));  // emptied: removed
  EXPECT_FALSE(fs::exists(root / "ef"));
  EXPECT_FALSE(fs::exists(root / "loose.cues"));
  const CacheUse after = cache_use(root.string());
  EXPECT_EQ(after.other_entries, 0u);
  EXPECT_EQ(after.entries, 2u);
}

TEST(CacheFolder, AMissingFolderOrAFileIsAnInputError) {
  const sot::testing::ScratchDir dir("cache-use");
  EXPECT_THROW(cache_use(dir.str() + "/nosuch"), InputError);
  std::ofstream(dir.str() + "/f") << "x";
  EXPECT_THROW(prune_cache(dir.str() + "/f"), InputError);
}

TEST(EntryStore, GivesBackWhatItStoredAndCountsMissesRejectsAndFaults) {
  sot::testing::ScratchDir dir("entry-store");
  EntryStore store(dir.str() + "/c", {"test cache", {'S', 'O', 'T', 'T', 'E', 'S', 'T', '\0'}, 3, ".test", true});
  const Hash128 key{0x1234, 0xabcd};
  const std::string path = store.entry_path("tok", key);
  // <part>/<2 hex>/<name>-<key hex><extension>
  EXPECT_EQ(path, program_cache_part(dir.str() + "/c") + "/" + key.hex().substr(0, 2) + "/tok-" + key.hex() + ".test");
  EXPECT_FALSE(store.load(path, key));  // no file: a miss, not a reject
  EXPECT_EQ(store.stats().rejected, 0u);
  ASSERT_TRUE(store.store(path, key, "payload"));
  EXPECT_EQ(store.load(path, key), std::optional<std::string>("payload"));
  EXPECT_FALSE(store.load(path, {key.lo + 1, key.hi}));  // another key's file
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 1);  // truncated
  EXPECT_FALSE(store.load(path, key));
  std::ofstream(dir.str() + "/plain") << "x";
  EXPECT_FALSE(store.store(dir.str() + "/plain/sub/e.test", key, "p"));  // a file where a folder should be
  const EntryStoreStats s = store.stats();
  EXPECT_EQ(s.hits, 1u);
  EXPECT_EQ(s.rejected, 2u);
  EXPECT_EQ(s.stored, 1u);
  EXPECT_EQ(s.store_failures, 1u);
  // Without fan-out the entry sits in the program's part itself.
  EntryStore flat(dir.str() + "/f", {"flat cache", {'S', 'O', 'T', 'F', 'L', 'A', 'T', '\0'}, 1, ".flat", false});
  EXPECT_EQ(flat.entry_path("tok", key), program_cache_part(dir.str() + "/f") + "/tok-" + key.hex() + ".flat");
}

TEST(EntryStore, ItsErrorsNameTheFolderOrTheCacheNeverAFlag) {
  sot::testing::ScratchDir dir("entry-store-errors");
  const EntryStore::Kind kind{"test cache", {'S', 'O', 'T', 'T', 'E', 'S', 'T', '\0'}, 1, ".test", false};
  try {
    EntryStore("", kind);
    FAIL() << "an empty name was taken";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "empty test cache folder name");
  }
  std::ofstream(dir.str() + "/file") << "x";
  try {
    EntryStore(dir.str() + "/file", kind);
    FAIL() << "a file was taken";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir.str() + "/file");
    EXPECT_EQ(e.where(), "");
  }
}

}  // namespace

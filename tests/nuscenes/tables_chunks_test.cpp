// The record splitter of the table reader against generated files whose record boundaries
// are known: strings full of brackets, escaped quotes and backslashes, nested values, odd
// whitespace, records longer than a chunk.
#include <gtest/gtest.h>

#include <random>

#include "datasets/nuscenes/json_chunks.hpp"
#include "tests/nuscenes/tables_fixture.hpp"

namespace sot::nuscenes {
namespace {

std::string random_string(std::mt19937_64& rng) {
  static const std::vector<std::string> pieces = {"a", "{", "}", "[", "]", "\\\"", "\\\\", " ", "|", ",", ":",
                                                  "\\n", "\\u005d", "xyz0123456789", "\xc3\xbc"};
  std::string s = "\"";
  const std::size_t n = rng() % 40;
  for (std::size_t i = 0; i < n; ++i) s += pieces[rng() % pieces.size()];
  return s + "\"";
}

std::string random_value(std::mt19937_64& rng, int depth) {
  switch (rng() % (depth > 3 ? 3 : 5)) {
    case 0: return random_string(rng);
    case 1: return std::to_string(static_cast<int>(rng() % 2000) - 1000);
    case 2: return rng() % 2 ? "true" : "null";
    case 3: {
      std::string s = "[";
      for (std::size_t i = 0, n = rng() % 4; i < n; ++i) s += (i ? ", " : "") + random_value(rng, depth + 1);
      return s + "]";
    }
    default: {
      std::string s = "{";
      for (std::size_t i = 0, n = rng() % 4; i < n; ++i) {
        s += (i ? ",\n" : "") + random_string(rng) + ": " + random_value(rng, depth + 1);
      }
      return s + "}";
    }
  }
}

TEST(TablesChunks, SplitsExactlyAtRecordBoundaries) {
  std::mt19937_64 rng(3);
  const std::string spaces[] = {"", " ", "\n", "\r\n\t ", "  \n  "};
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<std::string> records;
    std::string text = spaces[rng() % 5] + "[" + spaces[rng() % 5];
    const std::size_t n = trial == 0 ? 0 : 1 + rng() % 60;
    for (std::size_t r = 0; r < n; ++r) {
      std::string record = "{";
      for (std::size_t f = 0, fields = 1 + rng() % 6; f < fields; ++f) {
        record += (f ? "," + spaces[rng() % 5] : "") + random_string(rng) + ":" + spaces[rng() % 5] + random_value(rng, 0);
      }
      if (rng() % 4 == 0) record += ", \"long\": \"" + std::string(200 + rng() % 300, 'q') + "\"";
      record += "}";
      records.push_back(record);
      text += (r ? spaces[rng() % 5] + "," + spaces[rng() % 5] : "") + record;
    }
    text += spaces[rng() % 5] + "]" + spaces[rng() % 5];
    testing::ScratchDir dir("chunks");
    const auto path = dir.path() / "t.json";
    testing::write_text(path, text);
    for (std::size_t chunk : {std::size_t{1}, std::size_t{13}, std::size_t{64}, std::size_t{100}, std::size_t{4096}}) {
      SCOPED_TRACE("trial " + std::to_string(trial) + ", chunk " + std::to_string(chunk));
      json::RecordChunker chunker(path.string(), chunk);
      json::RecordChunk c;
      std::vector<std::string> got;
      while (chunker.next(c)) {
        ASSERT_FALSE(c.trailing_error.has_value()) << c.trailing_error->what();
        ASSERT_EQ(c.first_record, static_cast<std::int64_t>(got.size()));
        for (std::size_t k = 0; k < c.count(); ++k) got.emplace_back(c.record(k));
        if (c.count() > 0) {
          // The chunk text is itself a JSON array of exactly those records.
          ASSERT_EQ(c.text().front(), '[');
          ASSERT_EQ(c.text().back(), ']');
          ASSERT_EQ(c.text().substr(1, c.text().size() - 2).find(std::string(c.record(0))), 0u);
        }
        chunker.recycle(c);
      }
      ASSERT_EQ(got, records);
    }
  }
}

TEST(TablesChunks, DetectsBadNestingInsideLongRecords) {
  testing::ScratchDir dir("chunks-bad");
  const auto path = dir.path() / "t.json";
  const std::string pad(100, 'x');
  testing::write_text(path, "[{\"a\": \"" + pad + "]\", \"b\": [1, 2}]");
  for (std::size_t chunk : {std::size_t{1}, std::size_t{4096}}) {
    json::RecordChunker chunker(path.string(), chunk);
    json::RecordChunk c;
    ASSERT_TRUE(chunker.next(c));
    ASSERT_TRUE(c.trailing_error.has_value());
    EXPECT_EQ(std::string(c.trailing_error->what()),
              path.string() + ": record 0: malformed JSON at byte " + std::to_string(pad.size() + 22) +
                  ": mismatched '}'");
    EXPECT_FALSE(chunker.next(c));
  }
}

}  // namespace
}  // namespace sot::nuscenes

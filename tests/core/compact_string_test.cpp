// CompactString (src/core/compact_string.hpp): the same text as std::string at every length,
// through copies, moves and assignments, inline (<= 15 characters) and on the heap.
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "src/core/compact_string.hpp"

namespace sot {
namespace {

std::string text_of_length(std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) s.push_back(static_cast<char>('a' + i % 26));
  return s;
}

TEST(CompactString, HoldsEveryLengthAsStdString) {
  for (std::size_t n : {0u, 1u, 3u, 14u, 15u, 16u, 17u, 80u, 1000u}) {
    const std::string expected = text_of_length(n);
    const CompactString s(expected);
    EXPECT_EQ(s.size(), n);
    EXPECT_EQ(s.empty(), n == 0);
    EXPECT_EQ(s.view(), expected);
    EXPECT_EQ(std::string(s.c_str()), expected);  // NUL-terminated
    EXPECT_EQ(s.str(), expected);
    EXPECT_TRUE(s == expected);
    EXPECT_TRUE(s == expected.c_str());
    EXPECT_FALSE(s == expected + "x");
    EXPECT_EQ("<" + s + ">", "<" + expected + ">");
  }
}

TEST(CompactString, KeepsEmbeddedNulAndAnyByte) {
  const std::string bytes("a\0b\xff", 4);
  const CompactString s(bytes);
  EXPECT_EQ(s.size(), 4u);
  EXPECT_EQ(s.view(), bytes);
  const std::string longer = bytes + text_of_length(20) + bytes;
  EXPECT_EQ(CompactString(longer).view(), longer);
}

TEST(CompactString, CopiesMovesAndAssignmentsKeepTheText) {
  for (std::size_t n : {5u, 15u, 40u}) {
    const std::string t = text_of_length(n);
    CompactString a(t);
    CompactString b(a);
    EXPECT_EQ(b, a);
    CompactString c(std::move(a));
    EXPECT_EQ(c.view(), t);
    EXPECT_TRUE(a.empty());  // NOLINT: moved-from is empty by contract
    a = c;
    EXPECT_EQ(a.view(), t);
    a = a;  // self-assignment
    EXPECT_EQ(a.view(), t);
    b = std::move(c);
    EXPECT_EQ(b.view(), t);
    b = "short";
    EXPECT_EQ(b.view(), "short");
    b = text_of_length(30);
    EXPECT_EQ(b.view(), text_of_length(30));
    b.clear();
    EXPECT_TRUE(b.empty());
    a = a.view().substr(1);  // from a view into itself
    EXPECT_EQ(a.view(), t.substr(1));
  }
  std::vector<CompactString> v;
  for (int i = 0; i < 100; ++i) v.emplace_back(text_of_length(static_cast<std::size_t>(i)));
  for (int i = 0; i < 100; ++i) EXPECT_EQ(v[static_cast<std::size_t>(i)].size(), static_cast<std::size_t>(i));
  EXPECT_EQ(sizeof(CompactString), 16u);
}

}  // namespace
}  // namespace sot

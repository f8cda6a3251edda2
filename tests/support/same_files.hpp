#pragma once
// Comparing the files of two runs: byte for byte (without printing megabytes on failure), and
// reports without the line that names their predictions' path (it differs between folders).
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "src/core/atomic_file.hpp"

namespace sot::testing {

/// Whether two files exist and hold the same bytes.
inline ::testing::AssertionResult same_bytes(const std::string& a, const std::string& b) {
  if (!std::filesystem::is_regular_file(a) || !std::filesystem::is_regular_file(b))
    return ::testing::AssertionFailure() << a << " or " << b << " is missing";
  const std::string x = sot::read_file(a), y = sot::read_file(b);
  if (x == y) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << a << " (" << x.size() << " bytes) and " << b << " (" << y.size() << " bytes) differ";
}

/// A report file without its "# Predictions: PATH" line.
inline std::string report_without_paths(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) return "(missing " + path + ")";
  std::string text = sot::read_file(path), out;
  for (std::size_t begin = 0; begin < text.size();) {
    std::size_t end = text.find('\n', begin);
    end = end == std::string::npos ? text.size() : end + 1;
    if (text.compare(begin, 14, "# Predictions:") != 0) out.append(text, begin, end - begin);
    begin = end;
  }
  return out;
}

}  // namespace sot::testing

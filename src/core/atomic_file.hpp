#pragma once
// Atomic output: every file the project writes goes to `<path>.tmp.<pid>` first and is renamed
// into place, so a killed run never leaves a half-written result.
#include <string>
#include <string_view>

namespace sot {

/// Writes bytes to path atomically, creating parent folders. Throws InputError on failure.
void write_file_atomically(const std::string& path, std::string_view bytes);

/// Reads a whole file. Throws InputError naming the file when it cannot be read.
std::string read_file(const std::string& path);

}  // namespace sot

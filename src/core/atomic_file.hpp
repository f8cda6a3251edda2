#pragma once
// Atomic output: every file the project writes goes to `<path>.tmp.<pid>` first and is renamed
// into place, so a killed run never leaves a half-written result (an interrupted run removes the
// temporary file too, see interrupt_cleanup.hpp).
#include <string>
#include <string_view>

namespace sot {

/// Writes bytes to path atomically, creating parent folders. Throws InputError naming the path and
/// the system's reason (e.g. "Permission denied") on failure.
void write_file_atomically(const std::string& path, std::string_view bytes);

/// Reads a whole file: a regular file by its size, anything else that can be read (a pipe such as
/// /dev/stdin, a character device) by streaming to its end. Throws InputError naming the file when
/// it is a directory ("is a directory"), cannot be opened (the system's reason) or fails to read.
std::string read_file(const std::string& path);

}  // namespace sot

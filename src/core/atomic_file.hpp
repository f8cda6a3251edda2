#pragma once
// Atomic output: every file the project writes goes to `<path>.tmp.<pid>` first, is synced to
// the disk and renamed into place (the folder synced after), so a killed run never leaves a
// half-written result and a power loss leaves the old file or the whole new one, never an empty
// one (an interrupted run removes the temporary file too, see interrupt_cleanup.hpp).
#include <cstddef>
#include <memory>
#include <cstdint>
#include <string>
#include <string_view>

namespace sot {

class CleanupOnInterrupt;
class WriteInProgress;

/// The one atomic writer: a file streamed into `<path>.tmp.<pid>` and moved into place by commit()
/// (synced, renamed, the folder synced; above). A writer destroyed uncommitted removes its
/// temporary file, so an error or an exception on the way leaves the old file as it was. Every
/// error is an InputError naming `path` and the system's reason.
class AtomicFileWriter {
 public:
  /// Creates the parent folders and the temporary file.
  explicit AtomicFileWriter(std::string path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  void write(std::string_view bytes);
  /// Syncs, closes and renames the file into place. Nothing may be written after it.
  void commit();
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void fail(const std::string& what, int err);
  std::string path_, tmp_;
  std::unique_ptr<WriteInProgress> writing_;     ///< an interrupt waits for this file
  std::unique_ptr<CleanupOnInterrupt> cleanup_;  ///< and then removes its temporary file
  int fd_ = -1;
};

/// Writes bytes to path atomically and durably (AtomicFileWriter), creating parent folders. Throws InputError naming the path and
/// the system's reason (e.g. "Permission denied") on failure.
void write_file_atomically(const std::string& path, std::string_view bytes);

/// Removes the temporary files `<name>.tmp.<pid>` in `folder` (not below it) whose process is no
/// longer alive: what a killed writer leaves. A live process's file, and every other file, stays.
/// Returns how many were removed; a folder that cannot be listed removes none.
int remove_dead_temporaries(const std::string& folder);

/// What read_file streams at most from a file that is not a regular one (a pipe, a device).
inline constexpr std::size_t kMaxStreamedBytes = std::size_t{4} << 30;

/// Reads a whole file: a regular file by its size, anything else that can be read (a pipe such as
/// /dev/stdin, a character device) by streaming to its end, at most `max_streamed` bytes
/// (/dev/zero has no end). Throws InputError naming the file when it is a directory ("is a
/// directory"), cannot be opened (the system's reason), fails to read or streams past the limit.
std::string read_file(const std::string& path, std::size_t max_streamed = kMaxStreamedBytes);

/// Reads a whole file of at most `max_bytes`, whatever its kind: a regular file larger than that is
/// refused by its size before a byte is read, and any file once it passes the bound ("<size> is
/// larger than the <N> MiB <what>"). read_file's other errors.
std::string read_file_at_most(const std::string& path, std::uint64_t max_bytes, const std::string& what);

}  // namespace sot

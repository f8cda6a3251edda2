#pragma once
// Paths to remove when the program is interrupted (SIGINT, SIGTERM, SIGHUP): temporary files of
// atomic writes and staging folders. Library code registers them for as long as they exist; the
// program's signal handling (src/cli/main.cpp) calls remove_registered_paths() before it dies, so
// an interrupted run leaves neither `.tmp.<pid>` files nor half-written folders behind.
#include <string>

namespace sot {

/// Registers `path` (a file or a folder, removed recursively) while the object lives.
class CleanupOnInterrupt {
 public:
  explicit CleanupOnInterrupt(std::string path);
  ~CleanupOnInterrupt();
  CleanupOnInterrupt(const CleanupOnInterrupt&) = delete;
  CleanupOnInterrupt& operator=(const CleanupOnInterrupt&) = delete;

 private:
  long id_;
};

/// Held while one output file is written (folders created, bytes written, renamed): the cleanup
/// waits for writes in progress and lets no new one start, so no worker thread recreates a folder
/// after it was removed.
class WriteInProgress {
 public:
  WriteInProgress();
  ~WriteInProgress();
  WriteInProgress(const WriteInProgress&) = delete;
  WriteInProgress& operator=(const WriteInProgress&) = delete;
};

/// Waits for the writes in progress, blocks every later write and registration change for good
/// (the process is about to die), then removes every registered path, ignoring errors. Called
/// once, from the signal-handling thread.
void remove_registered_paths() noexcept;

}  // namespace sot

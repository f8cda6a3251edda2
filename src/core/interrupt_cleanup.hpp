#pragma once
// Paths to remove when the program is interrupted (SIGINT, SIGTERM, SIGHUP): temporary files of
// atomic writes and staging folders. Library code registers them for as long as they exist; the
// program's signal handling (src/app/main.cpp) calls remove_registered_paths() before it dies, so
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

/// Removes every registered path (ignoring errors) and blocks further registrations' removal
/// races by holding the registry lock. Called once, from the signal-handling thread.
void remove_registered_paths() noexcept;

}  // namespace sot

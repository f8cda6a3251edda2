#include "src/core/cache_folder.hpp"

#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"

namespace sot {

void probe_cache_folder(const std::string& folder, std::string_view what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(folder, ec) && !fs::is_directory(folder, ec)) throw InputError(folder, "", "the " + std::string(what) + " must be a folder");
  fs::create_directories(folder, ec);
  if (ec) throw InputError(folder, "", "cannot create the " + std::string(what) + " folder: " + ec.message());
  // Writable now, not after the first tracklet: a probe written atomically and removed.
  const std::string probe = (fs::path(folder) / (".probe-" + std::to_string(::getpid()))).string();
  try {
    write_file_atomically(probe, "");
  } catch (const InputError& e) {
    throw InputError(folder, "", "the " + std::string(what) + " folder cannot be written (" + e.what() + ")");
  }
  fs::remove(probe, ec);
}

void CacheWriteFaults::record(const std::string& reason) noexcept {
  if (count_++ > 0) return;
  try {
    std::cerr << "sotbench: warning: " << what_ << ": an entry could not be stored (" << reason
              << "); the run goes on without it, and later such failures are counted, not printed\n";
  } catch (...) {  // a warning never ends the run
  }
}

}  // namespace sot

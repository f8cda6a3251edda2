#include "src/core/program_identity.hpp"

#include <cstdint>
#include <fstream>
#include <set>
#include <string>
#include <sys/stat.h>

#include "src/core/atomic_file.hpp"
#include "src/core/modules.hpp"

namespace sot {
namespace {

// The mtime of a file in nanoseconds, and its size (for the shared libraries' identity).
bool stat_identity(const std::string& path, std::uint64_t& size, std::uint64_t& mtime_ns) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return false;
  size = static_cast<std::uint64_t>(st.st_size);
  mtime_ns = static_cast<std::uint64_t>(st.st_mtim.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(st.st_mtim.tv_nsec);
  return true;
}

}  // namespace

Hash128 compute_program_identity() {
  ContentHash h;
  h.add_string("sotbench program");
  h.add_string(read_file("/proc/self/exe"));
  // The program's modules (src/core/modules.hpp) are part of it: loaded first, so that they and
  // the libraries they bring (libtorch) count whether or not this process has used them yet.
  modules::load_all();
  // Shared objects (libtorch, TBB, ...): path, size and mtime; hashing their bytes would cost
  // seconds (libtorch is hundreds of MB) and a package upgrade changes all three.
  std::set<std::string> libraries;
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);) {
    const std::size_t slash = line.find('/');
    if (slash == std::string::npos) continue;
    const std::string path = line.substr(slash);
    if (path.find(".so") != std::string::npos) libraries.insert(path);
  }
  for (const std::string& path : libraries) {
    std::uint64_t size = 0, mtime = 0;
    h.add_string(path);
    if (stat_identity(path, size, mtime)) h.add_u64(size).add_u64(mtime);
  }
  return h.digest();
}

const Hash128& program_identity() {
  static const Hash128 identity = compute_program_identity();
  return identity;
}

}  // namespace sot

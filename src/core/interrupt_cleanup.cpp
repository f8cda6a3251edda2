#include "src/core/interrupt_cleanup.hpp"

#include <filesystem>
#include <map>
#include <mutex>

namespace sot {
namespace {

struct Registry {
  std::mutex mutex;
  std::map<long, std::string> paths;
  long next_id = 0;
};

Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

CleanupOnInterrupt::CleanupOnInterrupt(std::string path) {
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  id_ = r.next_id++;
  r.paths.emplace(id_, std::move(path));
}

CleanupOnInterrupt::~CleanupOnInterrupt() {
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  r.paths.erase(id_);
}

void remove_registered_paths() noexcept {
  Registry& r = registry();
  r.mutex.lock();  // kept locked: the process is about to die, nothing may register or unregister
  for (const auto& [id, path] : r.paths) {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
}

}  // namespace sot

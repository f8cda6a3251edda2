#include "src/core/interrupt_cleanup.hpp"

#include <pthread.h>

#include <filesystem>
#include <map>
#include <mutex>

namespace sot {
namespace {

struct Registry {
  std::mutex mutex;
  std::map<long, std::string> paths;
  long next_id = 0;
  pthread_rwlock_t writes;  ///< shared: a write in progress; exclusive: the cleanup

  Registry() {
    pthread_rwlockattr_t attr;
    pthread_rwlockattr_init(&attr);
    // The cleanup must not starve behind a stream of overlapping writes on many threads.
    pthread_rwlockattr_setkind_np(&attr, PTHREAD_RWLOCK_PREFER_WRITER_NONRECURSIVE_NP);
    pthread_rwlock_init(&writes, &attr);
    pthread_rwlockattr_destroy(&attr);
  }
};

Registry& registry() {
  static Registry* r = new Registry;  // never destroyed: used until the process ends
  return *r;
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

WriteInProgress::WriteInProgress() { pthread_rwlock_rdlock(&registry().writes); }
WriteInProgress::~WriteInProgress() { pthread_rwlock_unlock(&registry().writes); }

void remove_registered_paths() noexcept {
  Registry& r = registry();
  pthread_rwlock_wrlock(&r.writes);  // kept: no write starts again
  r.mutex.lock();                    // kept: nothing registers or unregisters again
  for (const auto& [id, path] : r.paths) {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
}

}  // namespace sot

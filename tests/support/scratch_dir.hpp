#pragma once
// One temporary folder per use, removed when the object goes out of scope, also when an assertion
// fails or a test throws (RAII). Every test that needs a folder on disk uses this.
#include <filesystem>
#include <string>
#include <system_error>

#include <unistd.h>

namespace sot::testing {

class ScratchDir {
 public:
  /// Creates a fresh, empty folder <tmp>/sotbench-<name>-<pid>-<n> (n counts within the process).
  explicit ScratchDir(const std::string& name) {
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("sotbench-" + name + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    if (keep_) return;
    std::error_code ec;  // never throws from a destructor
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::string str() const { return path_.string(); }
  /// Leave the folder on disk (to look at a test's output).
  void keep() { keep_ = true; }
  /// A path inside the folder.
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
  bool keep_ = false;
};

}  // namespace sot::testing

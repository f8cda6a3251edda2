#include "src/core/staged_folder.hpp"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "src/core/error.hpp"
#include "src/core/error_text.hpp"

namespace sot {
namespace {

namespace fs = std::filesystem;

/// The target as an absolute, normal path without a trailing separator ("out/" -> "/cwd/out").
fs::path normal_target(const std::string& target) {
  if (target.empty()) throw InputError("", "", "empty output folder name");
  fs::path p = fs::absolute(fs::path(target)).lexically_normal();
  if (!p.has_filename()) p = p.parent_path();  // "/a/b/" -> "/a/b"
  if (p == p.root_path() || p.filename() == "..") throw InputError(target, "", "not usable as an output folder");
  return p;
}

std::string staging_prefix(const fs::path& target) { return target.filename().string() + ".partial-"; }

/// Removes siblings `<name>.partial-<pid>` whose process is gone (left by a SIGKILL).
void remove_stale_staging(const fs::path& target) {
  std::error_code ec;
  const std::string prefix = staging_prefix(target);
  for (fs::directory_iterator it(target.parent_path(), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    if (pid == ::getpid() || (::kill(pid, 0) != 0 && errno == ESRCH)) {
      std::error_code ignored;
      fs::remove_all(it->path(), ignored);
    }
  }
}

/// The nearest existing folder at or above p.
fs::path existing_ancestor(fs::path p) {
  std::error_code ec;
  while (!p.empty() && !fs::exists(p, ec) && p != p.root_path()) p = p.parent_path();
  return p;
}

}  // namespace

void check_output_folder(const std::string& target_text, const ReplacePolicy& policy) {
  const fs::path target = normal_target(target_text);
  std::error_code ec;
  const fs::file_status st = fs::status(target, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) throw InputError(target_text, "", "exists and is not a folder");
    if (!policy.replace_any) {
      for (fs::directory_iterator it(target, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (policy.owned && policy.owned(name)) continue;
        throw InputError(target_text, "",
                         "folder is not empty (it holds " + quote_for_error(name) + ")" +
                             (policy.hint.empty() ? "" : "; " + policy.hint));
      }
      if (ec) throw InputError(target_text, "", "cannot list the folder: " + ec.message());
    }
  }
  // The parent (or the nearest existing ancestor, where folders will be created) must be writable.
  const fs::path ancestor = existing_ancestor(target.parent_path());
  if (!fs::is_directory(ancestor, ec)) throw InputError(target_text, "", ancestor.string() + " is not a folder");
  if (::access(ancestor.c_str(), W_OK | X_OK) != 0) {
    throw InputError(target_text, "", "cannot create the output folder in " + ancestor.string() + ": " + std::strerror(errno));
  }
}

StagedFolder::StagedFolder(const std::string& target, ReplacePolicy policy) : policy_(std::move(policy)) {
  check_output_folder(target, policy_);
  const fs::path t = normal_target(target);
  target_ = target;
  std::error_code ec;
  fs::create_directories(t.parent_path(), ec);
  if (ec) throw InputError(target, "", "cannot create the parent folder: " + ec.message());
  remove_stale_staging(t);
  staging_ = (t.parent_path() / (staging_prefix(t) + std::to_string(::getpid()))).string();
  cleanup_ = std::make_unique<CleanupOnInterrupt>(staging_);
  int made = 0, err = 0;
  {
    const WriteInProgress writing;  // an interrupt's cleanup runs before or after, never between
    made = ::mkdir(staging_.c_str(), 0755);
    err = errno;
  }
  if (made != 0) {
    throw InputError(target, "", "cannot create the staging folder " + staging_ + ": " + std::strerror(err));
  }
}

StagedFolder::~StagedFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedFolder::commit() {
  check_output_folder(target_, policy_);
  const fs::path t = normal_target(target_);
  std::error_code ec;
  if (!fs::exists(t, ec)) {
    if (::rename(staging_.c_str(), t.c_str()) != 0) {
      throw InputError(target_, "", "cannot move the output into place: " + std::string(std::strerror(errno)));
    }
    committed_ = true;
    return;
  }
  // Swap the two folders in one step; the staging name then holds the previous output.
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, t.c_str(), RENAME_EXCHANGE) != 0) {
    if (errno != EINVAL && errno != ENOSYS) {
      throw InputError(target_, "", "cannot move the output into place: " + std::string(std::strerror(errno)));
    }
    // A file system without the exchange: move the old folder aside, then the new one in.
    const std::string old = staging_ + ".old";
    if (::rename(t.c_str(), old.c_str()) != 0 || ::rename(staging_.c_str(), t.c_str()) != 0) {
      throw InputError(target_, "", "cannot move the output into place: " + std::string(std::strerror(errno)));
    }
    fs::remove_all(old, ec);
    committed_ = true;
    return;
  }
  fs::remove_all(staging_, ec);
  committed_ = true;
}

}  // namespace sot

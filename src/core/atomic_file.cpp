#include "src/core/atomic_file.hpp"

#include <limits>

#include <functional>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>

#include "src/core/error.hpp"
#include "src/core/interrupt_cleanup.hpp"

namespace sot {
namespace {

std::string system_reason(int err) { return std::strerror(err); }

/// Closes a file descriptor when it goes out of scope.
struct FileDescriptor {
  int fd = -1;
  ~FileDescriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

AtomicFileWriter::AtomicFileWriter(std::string path) : path_(std::move(path)) {
  namespace fs = std::filesystem;
  const fs::path target(path_);
  if (path_.empty()) throw InputError("", "", "empty output file name");
  writing_ = std::make_unique<WriteInProgress>();
  std::error_code ec;
  if (target.has_parent_path() && !fs::is_directory(target.parent_path(), ec)) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw InputError(path_, "", "cannot create the output folder " + target.parent_path().string() + ": " + ec.message());
  }
  if (fs::is_directory(target, ec)) throw InputError(path_, "", "cannot write the output file: is a directory");
  tmp_ = path_ + ".tmp." + std::to_string(::getpid());
  cleanup_ = std::make_unique<CleanupOnInterrupt>(tmp_);
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(path_, "", "cannot create the output file: " + system_reason(errno));
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFileWriter::fail(const std::string& what, int err) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(tmp_.c_str());
  throw InputError(path_, "", what + ": " + system_reason(err));
}

void AtomicFileWriter::write(std::string_view bytes) {
  if (fd_ < 0) throw InputError(path_, "", "write after the file was committed or failed");
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("write failed", n < 0 ? errno : EIO);
    done += static_cast<std::size_t>(n);
  }
}

void AtomicFileWriter::commit() {
  if (fd_ < 0) throw InputError(path_, "", "commit after the file was committed or failed");
  // Synced before the rename: ext4 and others may otherwise commit the rename before the data,
  // and a power loss then leaves an empty file under the final name.
  if (::fsync(fd_) != 0 && errno != EINVAL) fail("write failed (sync)", errno);  // EINVAL: a file system that cannot sync
  const int closed = ::close(fd_);
  fd_ = -1;
  if (closed != 0) {
    const int err = errno;
    ::unlink(tmp_.c_str());
    throw InputError(path_, "", "write failed: " + system_reason(err));
  }
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp_.c_str());
    throw InputError(path_, "", "cannot move the output into place: " + system_reason(err));
  }
  // The rename itself reaches the disk with its folder (best effort: the file is whole either way).
  const std::filesystem::path target(path_);
  const std::string folder = target.has_parent_path() ? target.parent_path().string() : std::string(".");
  const FileDescriptor dir{::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)};
  if (dir.fd >= 0) (void)::fsync(dir.fd);
  cleanup_.reset();
  writing_.reset();
}

void write_file_atomically(const std::string& path, std::string_view bytes) {
  AtomicFileWriter out(path);
  out.write(bytes);
  out.commit();
}

int remove_dead_temporaries(const std::string& folder) {
  namespace fs = std::filesystem;
  int removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const std::size_t at = name.rfind(".tmp.");
    if (at == std::string::npos || at + 5 == name.size()) continue;
    long pid = 0;
    const char* first = name.data() + at + 5;
    const auto [end_ptr, err] = std::from_chars(first, name.data() + name.size(), pid);
    if (err != std::errc() || end_ptr != name.data() + name.size() || pid <= 0) continue;
    if (pid == static_cast<long>(::getpid())) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to know)
    std::error_code rm;
    if (fs::remove_all(it->path(), rm) > 0 && !rm) ++removed;
  }
  return removed;
}

namespace {

// The one read loop: a regular file into a buffer of its size, anything else (a pipe, a device, a
// file that grew) in blocks. `regular_limit` bounds every file by its size before a byte is read and
// while it grows, `stream_limit` what a non-regular file may stream; each throws `too_large(size
// text)`'s error.
std::string read_bounded(const std::string& path, std::uint64_t regular_limit, std::uint64_t stream_limit,
                         const std::function<InputError(const std::string&)>& too_large) {
  if (path.empty()) throw InputError("", "", "empty file name");
  FileDescriptor in{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (in.fd < 0) throw InputError(path, "", "cannot open file: " + system_reason(errno));
  struct stat st {};
  if (::fstat(in.fd, &st) != 0) throw InputError(path, "", "cannot read file status: " + system_reason(errno));
  if (S_ISDIR(st.st_mode)) throw InputError(path, "", "is a directory (expected a file)");
  const bool regular = S_ISREG(st.st_mode);
  if (regular && static_cast<std::uint64_t>(st.st_size) > regular_limit) throw too_large(std::to_string(st.st_size) + " bytes");
  std::string data(regular ? static_cast<std::size_t>(st.st_size) : 0, '\0');
  std::size_t got = 0;
  char block[1 << 16];
  for (;;) {
    const bool into_data = got < data.size();
    char* dst = into_data ? data.data() + got : block;
    const std::size_t want = into_data ? data.size() - got : sizeof block;
    const ssize_t n = ::read(in.fd, dst, want);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(path, "", "read failed: " + system_reason(errno));
    if (n == 0) break;
    if (into_data) {
      got += static_cast<std::size_t>(n);
    } else {
      data.resize(got);
      data.append(block, static_cast<std::size_t>(n));
      got = data.size();
      const std::uint64_t limit = regular ? regular_limit : stream_limit;
      if (got > limit) throw too_large("more than " + std::to_string(limit) + " bytes");
    }
  }
  data.resize(got);
  return data;
}

}  // namespace

std::string read_file(const std::string& path, std::size_t max_streamed) {
  return read_bounded(path, std::numeric_limits<std::uint64_t>::max(), max_streamed, [&](const std::string&) {
    return InputError(path, "", "not a regular file, and it streams more than " + std::to_string(max_streamed >> 20) +
                                    " MiB (a device such as /dev/zero?)");
  });
}

std::string read_file_at_most(const std::string& path, std::uint64_t max_bytes, const std::string& what) {
  return read_bounded(path, max_bytes, max_bytes, [&](const std::string& size) {
    return InputError(path, "", size + " is larger than the " + std::to_string(max_bytes >> 20) + " MiB " + what);
  });
}

}  // namespace sot

#include "datasets/nuscenes/json_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>

#include "src/core/error.hpp"

namespace sot::nuscenes::json {

TableWriter::TableWriter(std::string path)
    : path_(std::move(path)),
      tmp_(path_ + ".tmp." + std::to_string(::getpid())),
      writing_(std::make_unique<WriteInProgress>()),
      cleanup_(std::make_unique<CleanupOnInterrupt>(tmp_)),
      buf_(new char[kBuffer]) {
  std::error_code ec;
  const std::filesystem::path target(path_);
  if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path(), ec);
  if (ec) throw InputError(path_, "", "cannot create the output folder: " + ec.message());
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(path_, "", std::string("cannot create output file: ") + std::strerror(errno));
}

TableWriter::~TableWriter() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void TableWriter::write_out(const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd_, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw InputError(path_, "", std::string("write failed: ") + std::strerror(errno));
    }
    data += w;
    n -= static_cast<std::size_t>(w);
  }
}

void TableWriter::flush() {
  write_out(buf_.get(), pos_);
  pos_ = 0;
}

void TableWriter::string(std::string_view s) {
  bool plain = true;
  for (const char c : s) plain &= static_cast<unsigned char>(c) >= 0x20 && c != '"' && c != '\\';
  if (plain && s.size() + 2 <= kBuffer / 4) {
    reserve(s.size() + 2);
    put('"');
    put(s);
    put('"');
    return;
  }
  raw("\"");
  static constexpr char kDigits[] = "0123456789abcdef";
  for (const char c : s) {
    reserve(6);
    const auto u = static_cast<unsigned char>(c);
    switch (c) {
      case '"': put("\\\""); break;
      case '\\': put("\\\\"); break;
      case '\n': put("\\n"); break;
      case '\r': put("\\r"); break;
      case '\t': put("\\t"); break;
      case '\b': put("\\b"); break;
      case '\f': put("\\f"); break;
      default:
        if (u < 0x20) {
          put("\\u00");
          put(kDigits[u >> 4]);
          put(kDigits[u & 0xF]);
        } else {
          put(c);
        }
    }
  }
  raw("\"");
}

void TableWriter::commit() {
  flush();
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    ::unlink(tmp_.c_str());
    throw InputError(path_, "", std::string("write failed: ") + std::strerror(errno));
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp_.c_str());
    throw InputError(path_, "", std::string("cannot move output into place: ") + std::strerror(err));
  }
  cleanup_.reset();
  writing_.reset();
}

}  // namespace sot::nuscenes::json

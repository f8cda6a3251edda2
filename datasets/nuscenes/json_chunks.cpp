#include "datasets/nuscenes/json_chunks.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace sot::nuscenes::json {

struct RecordChunker::Scan {
  std::size_t record_begin = 0;  ///< offset of the open record's '{'
  std::size_t skip_until = 0;    ///< offsets below this are escaped characters
  std::uint64_t stack = 0;       ///< one bit per open bracket: 1 = '[', 0 = '{'
  int depth = 0;
  bool in_string = false;
};

namespace {
constexpr int kMaxDepth = 64;
constexpr std::size_t kTail = kChunkPadding + 1;  // ']' + padding after the text

bool is_space(char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; }

std::string describe_char(char c) {
  if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7F) {
    static constexpr char kDigits[] = "0123456789abcdef";
    const auto u = static_cast<unsigned char>(c);
    return std::string("byte 0x") + kDigits[u >> 4] + kDigits[u & 0xF];
  }
  return std::string("'") + c + "'";
}
}  // namespace

RecordChunker::RecordChunker(std::string path, std::size_t chunk_bytes)
    : path_(std::move(path)), chunk_bytes_(std::max<std::size_t>(chunk_bytes, 1)) {
  fd_ = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) {
    const int err = errno;
    if (err == ENOENT) throw InputError(path_, "", "table file not found");
    throw InputError(path_, "", std::string("cannot open table file: ") + std::strerror(err));
  }
  struct stat st {};
  if (::fstat(fd_, &st) == 0) file_size_ = static_cast<std::uint64_t>(st.st_size);
#ifdef POSIX_FADV_SEQUENTIAL
  ::posix_fadvise(fd_, 0, 0, POSIX_FADV_SEQUENTIAL);
#endif
}

void RecordChunker::recycle(RecordChunk& chunk) {
  if (!chunk.data) return;
  std::lock_guard<std::mutex> lock(pool_mutex_);
  pool_.emplace_back(std::move(chunk.data), chunk.capacity);
  std::sort(pool_.begin(), pool_.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  chunk.capacity = 0;
}

RecordChunker::~RecordChunker() {
  if (fd_ >= 0) ::close(fd_);
}

std::size_t RecordChunker::read_more(char* dst, std::size_t max_bytes) {
  std::size_t got = 0;
  while (got < max_bytes) {
    const ssize_t n = ::read(fd_, dst + got, max_bytes - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path_, "", std::string("cannot read table file: ") + std::strerror(errno));
    }
    if (n == 0) {
      eof_ = true;
      break;
    }
    got += static_cast<std::size_t>(n);
  }
  return got;
}

bool RecordChunker::next(RecordChunk& chunk) {
  if (failed_) return false;
  chunk.record_begin.clear();
  chunk.record_end.clear();
  chunk.trailing_error.reset();
  chunk.first_record = records_;

  // Bytes of the buffer in use: the carry, one read of chunk_bytes, the tail; doubled while
  // not even one record fits.
  std::size_t capacity = 1 + carry_.size() + chunk_bytes_ + kTail;
  chunk.data.reset();
  chunk.capacity = 0;
  {
    // Reuse a buffer handed back by recycle(): fresh multi-MB allocations cost page faults.
    std::lock_guard<std::mutex> lock(pool_mutex_);
    if (!pool_.empty() && pool_.back().second >= capacity) {
      chunk.capacity = pool_.back().second;
      chunk.data = std::move(pool_.back().first);
      pool_.pop_back();
    }
  }
  if (!chunk.data) {
    chunk.data.reset(new char[capacity]);
    chunk.capacity = capacity;
  }
  char* p = chunk.data.get();
  p[0] = ' ';
  std::memcpy(p + 1, carry_.data(), carry_.size());
  std::size_t filled = 1 + carry_.size();
  chunk.file_offset = consumed_ - 1;
  carry_.clear();

  State state = state_;
  Scan s;
  std::size_t i = 1;
  std::optional<InputError> error;
  const auto file_pos = [&](std::size_t offset) { return std::to_string(chunk.file_offset + offset); };
  const auto record_no = [&] { return "record " + std::to_string(records_ + static_cast<std::int64_t>(chunk.count())); };

  for (;;) {
    // Keep room for the closing ']' written after the last record, then the padding.
    if (!eof_ && filled + kTail < capacity) filled += read_more(p + filled, capacity - kTail - filled);
    std::memset(p + filled, 0, kChunkPadding);

    // Scan data[i, filled).
    while (i < filled && !error) {
      if (state != State::kInRecord) {
        const char c = p[i];
        if (is_space(c)) {
          ++i;
          continue;
        }
        switch (state) {
          case State::kStart:
            if (c == '[') {
              state = State::kFirst;
            } else {
              error.emplace(path_, "",
                            "malformed JSON at byte " + file_pos(i) + ": a table must be a JSON array, found " +
                                describe_char(c));
            }
            break;
          case State::kFirst:
          case State::kNext:
            if (c == '{') {
              s = Scan{};
              s.record_begin = i;
              s.depth = 1;
              state = State::kInRecord;
            } else if (c == ']' && state == State::kFirst) {
              state = State::kDone;
            } else {
              error.emplace(path_, record_no(),
                            "malformed JSON at byte " + file_pos(i) + ": expected a JSON object, found " +
                                describe_char(c));
            }
            break;
          case State::kAfterRecord:
            if (c == ',') {
              state = State::kNext;
            } else if (c == ']') {
              state = State::kDone;
            } else {
              error.emplace(path_, record_no(),
                            "malformed JSON at byte " + file_pos(i) + ": expected ',' or ']' before the record, found " +
                                describe_char(c));
            }
            break;
          case State::kDone:
            error.emplace(path_, "",
                          "malformed JSON at byte " + file_pos(i) + ": content after the end of the table (" +
                              describe_char(c) + ")");
            break;
          case State::kInRecord:
            break;
        }
        ++i;
        continue;
      }

      // Inside a record: only quotes, backslashes and brackets matter.
      bool closed = false;
      const auto handle = [&](std::size_t j) {
        if (j < s.skip_until) return;
        const char c = p[j];
        if (s.in_string) {
          if (c == '"') {
            s.in_string = false;
          } else if (c == '\\') {
            s.skip_until = j + 2;
          }
          return;
        }
        switch (c) {
          case '"':
            s.in_string = true;
            break;
          case '{':
          case '[':
            if (s.depth == kMaxDepth) {
              error.emplace(path_, record_no(),
                            "malformed JSON at byte " + file_pos(j) + ": nesting deeper than " +
                                std::to_string(kMaxDepth) + " levels");
              return;
            }
            s.stack = (s.stack << 1) | (c == '[' ? 1u : 0u);
            ++s.depth;
            break;
          case '}':
          case ']':
            if (((s.stack & 1u) != 0) != (c == ']')) {
              error.emplace(path_, record_no(),
                            "malformed JSON at byte " + file_pos(j) + ": mismatched '" + std::string(1, c) + "'");
              return;
            }
            s.stack >>= 1;
            if (--s.depth == 0) {
              chunk.record_begin.push_back(s.record_begin);
              chunk.record_end.push_back(j + 1);
              state = State::kAfterRecord;
              closed = true;
            }
            break;
          case '\\':
            error.emplace(path_, record_no(),
                          "malformed JSON at byte " + file_pos(j) + ": backslash outside a string");
            return;
          default:  // '|' matches the fast filter but means nothing here
            break;
        }
      };

#ifdef __SSE2__
      while (i < filled && !closed && !error) {
        // Fast path, 64 bytes without a backslash: the quote mask's prefix XOR marks the bytes
        // inside strings, and only brackets outside them are looked at one by one.
        if (i + 64 <= filled && i >= s.skip_until) {
          std::uint64_t quotes = 0, brackets = 0, backslashes = 0;
          for (int part = 0; part < 4; ++part) {
            const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i + 16 * part));
            const __m128i off = _mm_sub_epi8(_mm_or_si128(v, _mm_set1_epi8(0x20)), _mm_set1_epi8(0x7B));
            const auto shift = 16 * part;
            brackets |= std::uint64_t{static_cast<std::uint16_t>(_mm_movemask_epi8(
                            _mm_cmpeq_epi8(_mm_subs_epu8(off, _mm_set1_epi8(2)), _mm_setzero_si128())))}
                        << shift;
            quotes |= std::uint64_t{static_cast<std::uint16_t>(
                          _mm_movemask_epi8(_mm_cmpeq_epi8(v, _mm_set1_epi8('"'))))}
                      << shift;
            backslashes |= std::uint64_t{static_cast<std::uint16_t>(
                               _mm_movemask_epi8(_mm_cmpeq_epi8(v, _mm_set1_epi8('\\'))))}
                           << shift;
          }
          if (backslashes == 0) {
            std::uint64_t inside = quotes;  // prefix XOR: bit j = parity of quotes at 0..j
            inside ^= inside << 1;
            inside ^= inside << 2;
            inside ^= inside << 4;
            inside ^= inside << 8;
            inside ^= inside << 16;
            inside ^= inside << 32;
            if (s.in_string) inside = ~inside;
            std::uint64_t outside = brackets & ~inside;  // '|' also matches; handle() ignores it
            std::size_t next = i + 64;
            s.in_string = false;  // every bracket handled below is outside strings
            while (outside != 0) {
              const std::size_t j = i + static_cast<std::size_t>(__builtin_ctzll(outside));
              outside &= outside - 1;
              handle(j);
              if (error) break;
              if (closed) {
                next = j + 1;
                break;
              }
            }
            if (!closed) s.in_string = (inside >> 63) != 0;
            i = next;
            continue;
          }
        }
        const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i));
        // (c | 0x20) in '{'..'}' selects [ \ ] { | }; quotes separately.
        const __m128i off = _mm_sub_epi8(_mm_or_si128(v, _mm_set1_epi8(0x20)), _mm_set1_epi8(0x7B));
        const __m128i brackets = _mm_cmpeq_epi8(_mm_subs_epu8(off, _mm_set1_epi8(2)), _mm_setzero_si128());
        const __m128i quotes = _mm_cmpeq_epi8(v, _mm_set1_epi8('"'));
        unsigned mask = static_cast<unsigned>(_mm_movemask_epi8(_mm_or_si128(brackets, quotes)));
        const std::size_t width = std::min<std::size_t>(16, filled - i);
        if (width < 16) mask &= (1u << width) - 1;
        std::size_t next = i + width;
        while (mask != 0) {
          const std::size_t j = i + static_cast<std::size_t>(__builtin_ctz(mask));
          mask &= mask - 1;
          handle(j);
          if (error) break;
          if (closed) {
            next = j + 1;
            break;
          }
        }
        i = next;
      }
#else
      while (i < filled && !closed && !error) handle(i++);
#endif
    }

    if (error) break;
    const bool full = filled + kTail >= capacity;
    if (chunk.count() > 0 && (full || eof_)) break;
    if (eof_) break;
    if (full) {  // not even one whole record yet: grow the buffer
      capacity *= 2;
      if (capacity > chunk.capacity) {
        std::unique_ptr<char[]> bigger(new char[capacity]);
        std::memcpy(bigger.get(), p, filled);
        chunk.data = std::move(bigger);
        chunk.capacity = capacity;
        p = chunk.data.get();
      }
    }
  }

  if (!error && chunk.count() == 0 && eof_) {
    switch (state) {
      case State::kDone:
        failed_ = true;  // finished: nothing more to hand out
        return false;
      case State::kStart:
        error.emplace(path_, "", "malformed JSON: the file is empty, expected a JSON array");
        break;
      case State::kInRecord:
        error.emplace(path_, record_no(), "truncated JSON: the file ends inside the record");
        break;
      default:
        error.emplace(path_, "", "truncated JSON: the file ends before the closing ']' of the table");
        break;
    }
  }

  if (error) {
    chunk.trailing_error = std::move(error);
    failed_ = true;
  }
  if (chunk.count() > 0) {
    const std::size_t last_end = chunk.record_end.back();
    if (!failed_) {
      carry_.assign(p + last_end, filled - last_end);
      consumed_ = chunk.file_offset + last_end;
      state_ = State::kAfterRecord;
    }
    chunk.begin = chunk.record_begin.front() - 1;
    p[chunk.begin] = '[';
    p[last_end] = ']';
    chunk.end = last_end + 1;
    std::memset(p + chunk.end, 0, std::min(kChunkPadding, chunk.capacity - chunk.end));
    records_ += static_cast<std::int64_t>(chunk.count());
  } else {
    chunk.begin = chunk.end = 0;
  }
  return true;
}

}  // namespace sot::nuscenes::json

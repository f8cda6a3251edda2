#pragma once
// A string in 16 bytes (std::string takes 32): up to 15 characters inline, longer ones on the heap
// in one allocation of exactly their size. For the text fields of the multi-million-record
// nuScenes tables (sample_data's filename and fileformat, sample_annotation's visibility_token),
// where std::string's size would be a sixth of the dataset's memory.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

namespace sot {

class CompactString {
 public:
  CompactString() { set_inline_size(0); }
  CompactString(std::string_view text) { assign(text); }  // NOLINT: implicit, as std::string
  CompactString(const char* text) : CompactString(std::string_view(text)) {}  // NOLINT
  CompactString(const std::string& text) : CompactString(std::string_view(text)) {}  // NOLINT
  CompactString(const CompactString& other) { assign(other.view()); }
  CompactString(CompactString&& other) noexcept {
    std::memcpy(bytes_, other.bytes_, sizeof bytes_);
    other.set_inline_size(0);
  }
  CompactString& operator=(const CompactString& other) {
    if (this != &other) {
      CompactString copy(other);
      swap(copy);
    }
    return *this;
  }
  CompactString& operator=(CompactString&& other) noexcept {
    if (this != &other) {
      release();
      std::memcpy(bytes_, other.bytes_, sizeof bytes_);
      other.set_inline_size(0);
    }
    return *this;
  }
  CompactString& operator=(std::string_view text) {
    CompactString copy(text);
    swap(copy);
    return *this;
  }
  CompactString& operator=(const char* text) { return *this = std::string_view(text); }
  CompactString& operator=(const std::string& text) { return *this = std::string_view(text); }
  ~CompactString() { release(); }

  void swap(CompactString& other) noexcept {
    unsigned char t[sizeof bytes_];
    std::memcpy(t, bytes_, sizeof t);
    std::memcpy(bytes_, other.bytes_, sizeof t);
    std::memcpy(other.bytes_, t, sizeof t);
  }

  std::size_t size() const {
    if (!on_heap()) return kInline - bytes_[kTag];
    std::uint32_t n;
    std::memcpy(&n, bytes_ + sizeof(char*), sizeof n);
    return n;
  }
  bool empty() const { return size() == 0; }
  /// NUL-terminated.
  const char* c_str() const { return on_heap() ? heap_pointer() : reinterpret_cast<const char*>(bytes_); }
  const char* data() const { return c_str(); }
  std::string_view view() const { return {c_str(), size()}; }
  char operator[](std::size_t i) const { return c_str()[i]; }
  void clear() { *this = CompactString(); }
  operator std::string_view() const { return view(); }  // NOLINT: implicit, as std::string
  std::string str() const { return std::string(view()); }

  // Exact overloads for each kind of text, so that no comparison needs a choice of conversion.
  friend bool operator==(const CompactString& a, const CompactString& b) { return a.view() == b.view(); }
  friend bool operator==(const CompactString& a, std::string_view b) { return a.view() == b; }
  friend bool operator==(const CompactString& a, const std::string& b) { return a.view() == b; }
  friend bool operator==(const CompactString& a, const char* b) { return a.view() == b; }
  friend std::string operator+(std::string a, const CompactString& b) { return a.append(b.view()); }
  friend std::string operator+(const CompactString& a, const std::string& b) { return a.str().append(b); }

 private:
  static constexpr std::size_t kInline = 15;    ///< characters stored inline
  static constexpr std::size_t kTag = 15;       ///< the last byte: 15 - size inline (so a full one ends in NUL), kHeap else
  static constexpr unsigned char kHeap = 0xFF;

  bool on_heap() const { return bytes_[kTag] == kHeap; }
  const char* heap_pointer() const {
    char* p;
    std::memcpy(&p, bytes_, sizeof p);
    return p;
  }
  void set_inline_size(std::size_t n) {
    bytes_[n] = 0;
    bytes_[kTag] = static_cast<unsigned char>(kInline - n);
  }
  void assign(std::string_view text) {
    if (text.size() <= kInline) {
      std::memcpy(bytes_, text.data(), text.size());
      set_inline_size(text.size());
      return;
    }
    if (text.size() > UINT32_MAX - 1) throw std::length_error("CompactString: text longer than 4 GB");
    char* p = new char[text.size() + 1];
    std::memcpy(p, text.data(), text.size());
    p[text.size()] = 0;
    const auto n = static_cast<std::uint32_t>(text.size());
    std::memcpy(bytes_, &p, sizeof p);
    std::memcpy(bytes_ + sizeof p, &n, sizeof n);
    bytes_[kTag] = kHeap;
  }
  void release() {
    if (on_heap()) delete[] heap_pointer();
  }

  alignas(8) unsigned char bytes_[16];
};
static_assert(sizeof(CompactString) == 16);

}  // namespace sot

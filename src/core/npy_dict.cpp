#include "src/core/npy_dict.hpp"

#include "src/core/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <deque>
#include <limits>
#include <unordered_map>

#include "src/core/error.hpp"
#include "src/core/error_text.hpp"

namespace sot::npy {

std::size_t Array::size() const {
  std::size_t n = 1;
  for (const std::int64_t d : shape) n *= static_cast<std::size_t>(d);
  return n;
}

namespace {

// ---------------------------------------------------------------------------------------------
// The .npy header: magic, version, header length, a Python dict literal (numpy's format spec,
// np.lib.format). np.save of a dict writes {'descr': '|O', 'fortran_order': False, 'shape': (), }.

struct Header {
  std::string descr;
  bool fortran_order = false;
  std::vector<std::int64_t> shape;
  std::size_t end = 0;  ///< offset of the first byte after the header (the pickle)
};

class HeaderParser {
 public:
  HeaderParser(std::string_view text, const std::string& file) : s_(text), file_(file) {}

  Header parse() {
    Header h;
    bool seen_descr = false, seen_fortran = false, seen_shape = false;
    expect('{');
    while (skip_space(), peek() != '}') {
      const std::string key = string_literal();
      expect(':');
      if (key == "descr" && !seen_descr) {
        skip_space();
        if (peek() != '\'' && peek() != '"') fail("'descr' is not a string (a structured dtype?), so the file is not a pickled dict");
        h.descr = string_literal(), seen_descr = true;
      } else if (key == "fortran_order" && !seen_fortran) {
        h.fortran_order = boolean(), seen_fortran = true;
      } else if (key == "shape" && !seen_shape) {
        h.shape = int_tuple(), seen_shape = true;
      } else {
        fail("unexpected or repeated key " + quote_for_error(key) + " (numpy writes exactly descr, fortran_order, shape)");
      }
      skip_space();
      if (peek() == ',') ++i_;
      else if (peek() != '}') fail("expected ',' or '}' at header byte " + std::to_string(i_));
    }
    ++i_;
    skip_space();
    if (i_ != s_.size()) fail("text after the dict's '}'");
    if (!seen_descr || !seen_fortran || !seen_shape) fail("the header lacks one of descr, fortran_order, shape");
    return h;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const { throw InputError(file_, "npy header", why); }
  char peek() const { return i_ < s_.size() ? s_[i_] : '\0'; }
  void skip_space() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) ++i_;
  }
  void expect(char c) {
    skip_space();
    if (peek() != c) fail(std::string("expected '") + c + "' at header byte " + std::to_string(i_));
    ++i_;
  }
  std::string string_literal() {
    skip_space();
    const char q = peek();
    if (q != '\'' && q != '"') fail("expected a quoted string at header byte " + std::to_string(i_));
    const std::size_t start = ++i_;
    while (i_ < s_.size() && s_[i_] != q) {
      if (s_[i_] == '\\' || s_[i_] == '\n') fail("escapes and line breaks in header strings are not read");
      ++i_;
    }
    if (i_ == s_.size()) fail("unterminated string in the header");
    return std::string(s_.substr(start, i_++ - start));
  }
  bool boolean() {
    skip_space();
    if (s_.substr(i_, 4) == "True") return i_ += 4, true;
    if (s_.substr(i_, 5) == "False") return i_ += 5, false;
    fail("'fortran_order' is neither True nor False");
  }
  std::vector<std::int64_t> int_tuple() {
    std::vector<std::int64_t> out;
    expect('(');
    while (skip_space(), peek() != ')') {
      if (peek() < '0' || peek() > '9') fail("'shape' holds something other than non-negative integers");
      std::int64_t v = 0;
      while (peek() >= '0' && peek() <= '9') {
        if (v > (std::numeric_limits<std::int64_t>::max() - 9) / 10) fail("a dimension of 'shape' is too large");
        v = v * 10 + (s_[i_++] - '0');
      }
      if (peek() == 'L') ++i_;  // Python 2's long suffix, which numpy's reader also accepts
      out.push_back(v);
      skip_space();
      if (peek() == ',') ++i_;
      else if (peek() != ')') fail("expected ',' or ')' in 'shape'");
      if (out.size() > 64) fail("'shape' has more than 64 dimensions");
    }
    ++i_;
    return out;
  }

  std::string_view s_;
  const std::string& file_;
  std::size_t i_ = 0;
};

std::uint64_t little_endian(std::string_view b) {
  std::uint64_t v = 0;
  for (std::size_t k = b.size(); k-- > 0;) v = (v << 8) | static_cast<unsigned char>(b[k]);
  return v;
}

Header read_header(std::string_view bytes, const std::string& file) {
  const auto fail = [&](const std::string& why) { throw InputError(file, "npy header", why); };
  static constexpr std::string_view kMagic("\x93NUMPY", 6);
  if (bytes.substr(0, 6) != kMagic) {
    fail(bytes.size() < 6 ? "not a .npy file (" + std::to_string(bytes.size()) + " bytes, shorter than the magic)"
                          : "not a .npy file (no \\x93NUMPY magic)");
  }
  if (bytes.size() < 8) fail("truncated: the file ends inside the version");
  const int major = static_cast<unsigned char>(bytes[6]), minor = static_cast<unsigned char>(bytes[7]);
  if (minor != 0 || major < 1 || major > 3)
    fail(".npy format version " + std::to_string(major) + "." + std::to_string(minor) + " is not read (1.0, 2.0, 3.0)");
  const std::size_t len_bytes = major == 1 ? 2 : 4;
  if (bytes.size() < 8 + len_bytes) fail("truncated: the file ends inside the header length");
  const std::uint64_t len = little_endian(bytes.substr(8, len_bytes));
  if (len > kMaxHeaderBytes)
    fail("header length " + std::to_string(len) + " is over the bound of " + std::to_string(kMaxHeaderBytes) + " bytes");
  const std::size_t start = 8 + len_bytes;
  if (len > bytes.size() - start)
    fail("truncated: the header declares " + std::to_string(len) + " bytes, " + std::to_string(bytes.size() - start) + " remain");
  Header h = HeaderParser(bytes.substr(start, len), file).parse();
  h.end = start + len;
  if (h.descr != "|O") {
    fail("descr " + quote_for_error(h.descr) +
         ": a plain numeric .npy, not np.save of a dict (which writes a pickled object array, descr '|O')");
  }
  if (!h.shape.empty()) fail("an object array of " + std::to_string(h.shape.size()) + " dimensions, not the 0-d one np.save writes for a dict");
  return h;
}

// ---------------------------------------------------------------------------------------------
// UTF-8 as Python's pickle decodes it ('utf-8', 'surrogatepass'): calls each(code point) for
// every character; false when the text is not UTF-8.
template <class Each>
bool each_code_point(std::string_view s, Each&& each) {
  for (std::size_t i = 0; i < s.size();) {
    const auto b0 = static_cast<unsigned char>(s[i]);
    std::size_t n = 0;
    char32_t c = 0, least = 0;
    if (b0 < 0x80) n = 0, c = b0;
    else if ((b0 & 0xE0) == 0xC0) n = 1, c = b0 & 0x1Fu, least = 0x80;
    else if ((b0 & 0xF0) == 0xE0) n = 2, c = b0 & 0x0Fu, least = 0x800;
    else if ((b0 & 0xF8) == 0xF0) n = 3, c = b0 & 0x07u, least = 0x10000;
    else return false;
    if (n >= s.size() - i) return false;
    for (std::size_t k = 1; k <= n; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      if ((b & 0xC0) != 0x80) return false;
      c = (c << 6) | (b & 0x3Fu);
    }
    if (c < least || c > 0x10FFFF) return false;
    each(c);
    i += n + 1;
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// The pickle machine. Values live in an arena (ids, no reference counts: a list that contains
// itself through the memo is a cycle of ids, found by the conversion walk, never a leak).

enum class Kind : std::uint8_t { None, Bool, Int, Float, Str, Bytes, List, Tuple, Dict, Global, Dtype, Array, Scalar };

const char* kind_name(Kind k) {
  static constexpr std::array<const char*, 13> kNames = {"None", "bool", "int", "float", "str", "bytes", "list",
                                                        "tuple", "dict", "global", "numpy dtype", "ndarray", "numpy scalar"};
  return kNames[static_cast<std::size_t>(k)];
}

// The allow-list: the only callables a file may name (the global's module and name, exactly).
enum class Callable : std::uint8_t { Reconstruct, Ndarray, Dtype, FromBuffer, Scalar, CodecsEncode, Bytes };
struct AllowedGlobal {
  std::string_view module, name;
  Callable callable;
};
constexpr std::array<AllowedGlobal, 11> kAllowedGlobals = {{
    {"numpy.core.multiarray", "_reconstruct", Callable::Reconstruct},   // numpy 1.x ndarray
    {"numpy._core.multiarray", "_reconstruct", Callable::Reconstruct},  // numpy 2.x
    {"numpy", "ndarray", Callable::Ndarray},                            // only as _reconstruct's argument
    {"numpy", "dtype", Callable::Dtype},
    {"numpy.core.numeric", "_frombuffer", Callable::FromBuffer},        // protocol 5 ndarray
    {"numpy._core.numeric", "_frombuffer", Callable::FromBuffer},
    {"numpy.core.multiarray", "scalar", Callable::Scalar},              // numpy scalars
    {"numpy._core.multiarray", "scalar", Callable::Scalar},
    {"_codecs", "encode", Callable::CodecsEncode},                      // protocol 2 bytes: encode(str, 'latin1')
    {"__builtin__", "bytes", Callable::Bytes},                          // protocol 2 empty bytes: bytes()
    {"builtins", "bytes", Callable::Bytes},
}};

struct Dtype {
  char kind = 'f';  ///< 'f', 'i', 'u', 'b', or 'O' (object)
  int item_bytes = 0;
  bool big_endian = false;
  bool built = false;
};

struct Node {
  Kind kind = Kind::None;
  bool flag = false;          ///< Bool: its value; Int: beyond int64 (unused value); Array: has its state
  std::int64_t integer = 0;   ///< Int; Global: the Callable; Array (numeric, with state): index in arrays_
  double real = 0;            ///< Float
  std::string_view text;      ///< Str (UTF-8), Bytes
  std::vector<std::uint32_t> items;  ///< List, Tuple, object Array's elements; Dict: key, value, key, value, ...
  Dtype dtype;                ///< Dtype; Array and Scalar: their dtype
};

const char* opcode_name(unsigned char op) {
  switch (op) {
    case 'I': return "INT"; case 'J': return "BININT"; case 'K': return "BININT1"; case 'M': return "BININT2";
    case 'L': return "LONG"; case 0x8a: return "LONG1"; case 0x8b: return "LONG4"; case 'S': return "STRING";
    case 'T': return "BINSTRING"; case 'U': return "SHORT_BINSTRING"; case 'B': return "BINBYTES";
    case 'C': return "SHORT_BINBYTES"; case 0x8e: return "BINBYTES8"; case 0x96: return "BYTEARRAY8";
    case 0x97: return "NEXT_BUFFER"; case 0x98: return "READONLY_BUFFER"; case 'N': return "NONE";
    case 0x88: return "NEWTRUE"; case 0x89: return "NEWFALSE"; case 'V': return "UNICODE";
    case 0x8c: return "SHORT_BINUNICODE"; case 'X': return "BINUNICODE"; case 0x8d: return "BINUNICODE8";
    case 'F': return "FLOAT"; case 'G': return "BINFLOAT"; case ']': return "EMPTY_LIST"; case 'a': return "APPEND";
    case 'e': return "APPENDS"; case 'l': return "LIST"; case ')': return "EMPTY_TUPLE"; case 't': return "TUPLE";
    case 0x85: return "TUPLE1"; case 0x86: return "TUPLE2"; case 0x87: return "TUPLE3"; case '}': return "EMPTY_DICT";
    case 'd': return "DICT"; case 's': return "SETITEM"; case 'u': return "SETITEMS"; case 0x8f: return "EMPTY_SET";
    case 0x90: return "ADDITEMS"; case 0x91: return "FROZENSET"; case '0': return "POP"; case '2': return "DUP";
    case '(': return "MARK"; case '1': return "POP_MARK"; case 'g': return "GET"; case 'h': return "BINGET";
    case 'j': return "LONG_BINGET"; case 'p': return "PUT"; case 'q': return "BINPUT"; case 'r': return "LONG_BINPUT";
    case 0x94: return "MEMOIZE"; case 0x82: return "EXT1"; case 0x83: return "EXT2"; case 0x84: return "EXT4";
    case 'c': return "GLOBAL"; case 0x93: return "STACK_GLOBAL"; case 'R': return "REDUCE"; case 'b': return "BUILD";
    case 'i': return "INST"; case 'o': return "OBJ"; case 0x81: return "NEWOBJ"; case 0x92: return "NEWOBJ_EX";
    case 0x80: return "PROTO"; case '.': return "STOP"; case 0x95: return "FRAME"; case 'P': return "PERSID";
    case 'Q': return "BINPERSID";
    default: return nullptr;
  }
}

class Machine {
 public:
  Machine(std::string_view bytes, std::size_t start, const std::string& file) : b_(bytes), pos_(start), file_(file) {}

  Dict run() {
    const std::size_t start = pos_;
    for (;;) {
      op_at_ = pos_;
      if (pos_ >= b_.size()) {
        op_ = 0;
        fail("truncated: the pickle ends without STOP");
      }
      op_ = static_cast<unsigned char>(b_[pos_++]);
      if (op_at_ == start ? op_ != 0x80 : op_ == 0x80) fail(op_at_ == start ? "the pickle does not start with PROTO" : "a second PROTO");
      if (op_ == '.') break;
      step();
    }
    if (pos_ != b_.size()) fail(std::to_string(b_.size() - pos_) + " bytes after the pickle's STOP");
    if (!marks_.empty()) fail("a MARK left open at STOP");
    if (stack_.size() != 1) fail("STOP with " + std::to_string(stack_.size()) + " objects on the stack (expected 1)");
    return to_dict(stack_.back());
  }

 private:
  // --- errors and input --------------------------------------------------------------------
  [[noreturn]] void fail(const std::string& why) const {
    const char* name = op_ ? opcode_name(op_) : nullptr;
    std::string where = "byte " + std::to_string(op_at_);
    if (name) where += std::string(" (") + name + ")";
    throw InputError(file_, where, why);
  }
  std::string_view take(std::uint64_t n) {
    if (n > b_.size() - pos_) {
      fail("truncated: " + std::to_string(n) + " bytes declared, " + std::to_string(b_.size() - pos_) + " remain in the file");
    }
    const std::string_view s = b_.substr(pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return s;
  }
  std::uint64_t unsigned_le(std::size_t n) { return little_endian(take(n)); }
  std::string_view line() {  // GLOBAL's, PUT's and GET's text arguments
    const std::size_t end = b_.find('\n', pos_);
    if (end == std::string_view::npos || end - pos_ > 256) fail("no line end within 256 bytes");
    const std::size_t length = end - pos_;
    return take(length + 1).substr(0, length);
  }
  std::uint64_t decimal(std::string_view s) {
    if (s.empty() || s.size() > 9) fail("memo index " + quote_for_error(s) + " is not a decimal number of at most 9 digits");
    std::uint64_t v = 0;
    for (const char c : s) {
      if (c < '0' || c > '9') fail("memo index " + quote_for_error(s) + " is not a decimal number");
      v = v * 10 + static_cast<std::uint64_t>(c - '0');
    }
    return v;
  }

  // --- the arena, the stack, the memo ------------------------------------------------------
  std::uint32_t make(Kind kind) {
    if (nodes_.size() >= kMaxObjects) fail("more than " + std::to_string(kMaxObjects) + " objects");
    nodes_.emplace_back().kind = kind;
    return static_cast<std::uint32_t>(nodes_.size() - 1);
  }
  void push(std::uint32_t id) {
    if (stack_.size() >= kMaxObjects) fail("more than " + std::to_string(kMaxObjects) + " objects on the stack");
    stack_.push_back(id);
  }
  std::uint32_t pop() {
    if (stack_.size() <= (marks_.empty() ? 0 : marks_.back())) fail("the stack is empty (down to its last MARK)");
    const std::uint32_t id = stack_.back();
    stack_.pop_back();
    return id;
  }
  std::uint32_t top() {
    if (stack_.size() <= (marks_.empty() ? 0 : marks_.back())) fail("the stack is empty (down to its last MARK)");
    return stack_.back();
  }
  std::vector<std::uint32_t> pop_to_mark() {
    if (marks_.empty()) fail("no MARK before it");
    std::vector<std::uint32_t> items(stack_.begin() + static_cast<std::ptrdiff_t>(marks_.back()), stack_.end());
    stack_.resize(marks_.back());
    marks_.pop_back();
    return items;
  }
  void put(std::uint64_t index) {
    if (memo_.size() >= kMaxObjects && memo_.find(index) == memo_.end()) fail("more than " + std::to_string(kMaxObjects) + " memo entries");
    memo_[index] = top();
  }
  void get(std::uint64_t index) {
    const auto it = memo_.find(index);
    if (it == memo_.end()) fail("memo index " + std::to_string(index) + " was never stored");
    push(it->second);
  }
  Node& node(std::uint32_t id) { return nodes_[id]; }
  Node& expect(std::uint32_t id, Kind kind, const char* what) {
    if (nodes_[id].kind != kind) fail(std::string(what) + " is a " + kind_name(nodes_[id].kind) + ", not a " + kind_name(kind));
    return nodes_[id];
  }

  // --- values --------------------------------------------------------------------------------
  void push_int(std::int64_t v, bool beyond = false) {
    const std::uint32_t id = make(Kind::Int);
    node(id).integer = v, node(id).flag = beyond;
    push(id);
  }
  void push_long(std::uint64_t n) {  // LONG1 / LONG4: n bytes of two's complement, little-endian
    const std::string_view s = take(n);
    if (n > 8) return push_int(0, true);
    std::uint64_t v = little_endian(s);
    if (n > 0 && n < 8 && (static_cast<unsigned char>(s[n - 1]) & 0x80)) v |= ~std::uint64_t{0} << (8 * n);
    push_int(static_cast<std::int64_t>(v));
  }
  void push_text(Kind kind, std::string_view s) {
    if (kind == Kind::Str && !each_code_point(s, [](char32_t) {})) fail("the string is not valid UTF-8");
    const std::uint32_t id = make(kind);
    node(id).text = s;
    push(id);
  }
  void push_global(std::string_view module, std::string_view name) {
    for (const AllowedGlobal& g : kAllowedGlobals) {
      if (g.module == module && g.name == name) {
        const std::uint32_t id = make(Kind::Global);
        node(id).integer = static_cast<std::int64_t>(g.callable);
        return push(id);
      }
    }
    fail("global " + quote_for_error(std::string(module) + "." + std::string(name)) +
         " is not allowed (only numpy's ndarray, dtype and scalar reconstructors and _codecs.encode; nothing in the file is run)");
  }

  void step() {
    switch (op_) {
      case 0x80: {  // PROTO
        const auto v = static_cast<unsigned char>(take(1)[0]);
        if (v < 2 || v > 5) fail("pickle protocol " + std::to_string(v) + " is not read (2 to 5)");
        return;
      }
      case 0x95: {  // FRAME: a length prefix only; the frame's bytes must be there
        const std::uint64_t n = unsigned_le(8);
        if (n > b_.size() - pos_) fail("truncated: the frame declares " + std::to_string(n) + " bytes, " + std::to_string(b_.size() - pos_) + " remain");
        return;
      }
      case '(':
        if (marks_.size() >= kMaxObjects) fail("too many MARKs");
        return marks_.push_back(stack_.size());
      case 'N': return push(make(Kind::None));
      case 0x88: case 0x89: {
        const std::uint32_t id = make(Kind::Bool);
        node(id).flag = op_ == 0x88;
        return push(id);
      }
      case 'J': return push_int(static_cast<std::int32_t>(static_cast<std::uint32_t>(unsigned_le(4))));
      case 'K': return push_int(static_cast<std::int64_t>(unsigned_le(1)));
      case 'M': return push_int(static_cast<std::int64_t>(unsigned_le(2)));
      case 0x8a: return push_long(unsigned_le(1));
      case 0x8b: {
        const auto n = static_cast<std::int32_t>(static_cast<std::uint32_t>(unsigned_le(4)));
        if (n < 0) fail("negative length");
        return push_long(static_cast<std::uint64_t>(n));
      }
      case 'G': {  // 8 bytes, big-endian IEEE double
        const std::string_view s = take(8);
        std::uint64_t v = 0;
        for (const char c : s) v = (v << 8) | static_cast<unsigned char>(c);
        const std::uint32_t id = make(Kind::Float);
        std::memcpy(&node(id).real, &v, sizeof v);
        return push(id);
      }
      case 0x8c: return push_text(Kind::Str, take(unsigned_le(1)));
      case 'X': return push_text(Kind::Str, take(unsigned_le(4)));
      case 0x8d: return push_text(Kind::Str, take(unsigned_le(8)));
      case 'C': return push_text(Kind::Bytes, take(unsigned_le(1)));
      case 'B': return push_text(Kind::Bytes, take(unsigned_le(4)));
      case 0x8e: case 0x96: return push_text(Kind::Bytes, take(unsigned_le(8)));
      case 0x97: case 0x98:
        fail("an out-of-band buffer (protocol 5 buffer_callback): the data is not in the file");
      case ']': return push(make(Kind::List));
      case ')': return push(make(Kind::Tuple));
      case '}': return push(make(Kind::Dict));
      case 0x85: case 0x86: case 0x87: {
        const std::size_t n = op_ - 0x84u;
        std::vector<std::uint32_t> items(n);
        for (std::size_t k = n; k-- > 0;) items[k] = pop();
        const std::uint32_t id = make(Kind::Tuple);
        node(id).items = std::move(items);
        return push(id);
      }
      case 't': {
        std::vector<std::uint32_t> items = pop_to_mark();
        const std::uint32_t id = make(Kind::Tuple);
        node(id).items = std::move(items);
        return push(id);
      }
      case 'a': {
        const std::uint32_t item = pop();
        auto& list = expect(top(), Kind::List, "APPEND's target").items;
        return list.push_back(item);
      }
      case 'e': {
        const std::vector<std::uint32_t> items = pop_to_mark();
        auto& list = expect(top(), Kind::List, "APPENDS' target").items;
        list.insert(list.end(), items.begin(), items.end());
        return;
      }
      case 's': {
        const std::uint32_t value = pop(), key = pop();
        auto& dict = expect(top(), Kind::Dict, "SETITEM's target").items;
        dict.push_back(key), dict.push_back(value);
        return;
      }
      case 'u': {
        const std::vector<std::uint32_t> items = pop_to_mark();
        if (items.size() % 2 != 0) fail("an odd number of keys and values");
        auto& dict = expect(top(), Kind::Dict, "SETITEMS' target").items;
        dict.insert(dict.end(), items.begin(), items.end());
        return;
      }
      case 'p': return put(decimal(line()));
      case 'q': return put(unsigned_le(1));
      case 'r': return put(unsigned_le(4));
      case 0x94: return put(memo_.size());
      case 'g': return get(decimal(line()));
      case 'h': return get(unsigned_le(1));
      case 'j': return get(unsigned_le(4));
      case 'c': {
        const std::string_view module = line();
        return push_global(module, line());
      }
      case 0x93: {
        const std::uint32_t name = pop(), module = pop();
        return push_global(expect(module, Kind::Str, "STACK_GLOBAL's module").text, expect(name, Kind::Str, "STACK_GLOBAL's name").text);
      }
      case 'R': {
        const std::uint32_t args = pop(), callable = pop();
        return push(reduce(callable, args));
      }
      case 'b': {
        const std::uint32_t state = pop();
        return build(top(), state);
      }
      default: {
        const char* name = opcode_name(op_);
        char hex[8];
        std::snprintf(hex, sizeof hex, "0x%02x", op_);
        fail(name ? std::string("opcode ") + name + " is not part of this format (nothing but numpy's own reductions is read)"
                  : std::string("unknown opcode ") + hex);
      }
    }
  }

  // --- numpy's reductions --------------------------------------------------------------------
  const std::vector<std::uint32_t>& args_of(std::uint32_t args, std::size_t n, const char* what) {
    const auto& items = expect(args, Kind::Tuple, "REDUCE's arguments").items;
    if (items.size() != n) fail(std::string(what) + " takes " + std::to_string(n) + " arguments, got " + std::to_string(items.size()));
    return items;
  }
  bool truth(std::uint32_t id, const char* what) {
    const Node& n = node(id);
    if (n.kind == Kind::Bool) return n.flag;
    if (n.kind == Kind::Int && !n.flag && (n.integer == 0 || n.integer == 1)) return n.integer == 1;
    fail(std::string(what) + " is a " + kind_name(n.kind) + ", not a bool");
  }

  std::uint32_t reduce(std::uint32_t callable, std::uint32_t args) {
    const auto which = static_cast<Callable>(expect(callable, Kind::Global, "REDUCE's callable").integer);
    switch (which) {
      case Callable::Reconstruct: {  // _reconstruct(ndarray, (0,), b'b'): an array waiting for its BUILD
        const auto& a = args_of(args, 3, "_reconstruct");
        const Node& cls = expect(a[0], Kind::Global, "_reconstruct's class");
        if (static_cast<Callable>(cls.integer) != Callable::Ndarray) fail("_reconstruct of something other than numpy.ndarray");
        expect(a[1], Kind::Tuple, "_reconstruct's shape");
        expect(a[2], Kind::Bytes, "_reconstruct's dtype code");
        return make(Kind::Array);
      }
      case Callable::Dtype: {  // dtype(code, align, copy)
        const auto& a = args_of(args, 3, "dtype");
        const std::string_view code = expect(a[0], Kind::Str, "dtype's code").text;
        truth(a[1], "dtype's align");
        truth(a[2], "dtype's copy");
        Dtype d;
        if (code.size() == 2 && (code[0] == 'f' || code[0] == 'i' || code[0] == 'u' || code[0] == 'b' || code[0] == 'O')) {
          d.kind = code[0], d.item_bytes = code[1] - '0';
        }
        const bool known = (d.kind == 'f' && (d.item_bytes == 4 || d.item_bytes == 8)) ||
                           ((d.kind == 'i' || d.kind == 'u') && (d.item_bytes == 1 || d.item_bytes == 2 || d.item_bytes == 4 || d.item_bytes == 8)) ||
                           (d.kind == 'b' && d.item_bytes == 1) || (d.kind == 'O' && d.item_bytes == 8);
        if (!known) fail("dtype " + quote_for_error(code) + " is not read (float32/64, int8-64, uint8-64, bool, object)");
        const std::uint32_t id = make(Kind::Dtype);
        node(id).dtype = d;
        return id;
      }
      case Callable::FromBuffer: {  // protocol 5: _frombuffer(buffer, dtype, shape, order)
        const auto& a = args_of(args, 4, "_frombuffer");
        const std::string_view order = expect(a[3], Kind::Str, "_frombuffer's order").text;
        if (order != "C" && order != "F") fail("_frombuffer's order " + quote_for_error(order) + " is neither 'C' nor 'F'");
        const std::uint32_t id = make(Kind::Array);
        fill_array(id, a[2], a[1], order == "F", a[0]);
        return id;
      }
      case Callable::Scalar: {  // scalar(dtype, item bytes)
        const auto& a = args_of(args, 2, "scalar");
        const Dtype d = expect(a[0], Kind::Dtype, "scalar's dtype").dtype;
        if (d.kind == 'O') fail("an object scalar is not read");
        const std::string_view data = expect(a[1], Kind::Bytes, "scalar's data").text;
        if (data.size() != static_cast<std::size_t>(d.item_bytes))
          fail("a scalar of " + std::to_string(d.item_bytes) + " bytes with " + std::to_string(data.size()) + " bytes of data");
        const std::uint32_t id = make(Kind::Scalar);
        node(id).dtype = d;
        return id;
      }
      case Callable::CodecsEncode: {  // protocol 2 pickles bytes b as _codecs.encode(b.decode('latin1'), 'latin1')
        const auto& a = args_of(args, 2, "_codecs.encode");
        if (expect(a[1], Kind::Str, "_codecs.encode's encoding").text != "latin1") fail("_codecs.encode with an encoding other than 'latin1'");
        charge(expect(a[0], Kind::Str, "_codecs.encode's text").text.size(), "_codecs.encode of one text again and again");
        std::string& out = owned_.emplace_back();
        bool latin1 = true;
        each_code_point(expect(a[0], Kind::Str, "_codecs.encode's text").text, [&](char32_t c) {
          latin1 = latin1 && c <= 0xFF;
          out.push_back(static_cast<char>(static_cast<unsigned char>(c & 0xFF)));
        });
        if (!latin1) fail("_codecs.encode of a character beyond latin1");
        const std::uint32_t id = make(Kind::Bytes);
        node(id).text = out;
        return id;
      }
      case Callable::Bytes:  // protocol 2's empty bytes: bytes()
        args_of(args, 0, "bytes");
        return make(Kind::Bytes);
      case Callable::Ndarray: break;
    }
    fail("REDUCE of numpy.ndarray itself (numpy reconstructs arrays through _reconstruct)");
  }

  void build(std::uint32_t target, std::uint32_t state) {
    Node& t = node(target);
    if (t.kind == Kind::Dtype && !t.dtype.built) {  // (3, byte order, subarray, names, fields, elsize, alignment, flags)
      const auto& s = expect(state, Kind::Tuple, "the dtype's state").items;
      if (s.size() != 8) fail("a dtype state of " + std::to_string(s.size()) + " items (numpy writes 8, version 3)");
      const Node& version = expect(s[0], Kind::Int, "the dtype state's version");
      if (version.flag || version.integer != 3) fail("dtype state version " + std::to_string(version.integer) + " is not read (3)");
      const std::string_view order = expect(s[1], Kind::Str, "the dtype's byte order").text;
      if (order != "<" && order != ">" && order != "|" && order != "=") fail("byte order " + quote_for_error(order) + " is not read");
      for (int k = 2; k < 5; ++k) {
        if (node(s[static_cast<std::size_t>(k)]).kind != Kind::None) fail("a structured or subarray dtype is not read");
      }
      for (int k = 5; k < 8; ++k) expect(s[static_cast<std::size_t>(k)], Kind::Int, "a dtype state's size or flags");
      node(target).dtype.big_endian = order == ">", node(target).dtype.built = true;
      return;
    }
    if (t.kind == Kind::Array && !t.flag) {  // (1, shape, dtype, is_fortran, data), or without the version
      const std::vector<std::uint32_t> s = expect(state, Kind::Tuple, "the array's state").items;
      if (s.size() != 5 && s.size() != 4) fail("an array state of " + std::to_string(s.size()) + " items (numpy writes 5)");
      const std::size_t o = s.size() - 4;
      if (o == 1) {
        const Node& version = expect(s[0], Kind::Int, "the array state's version");
        if (version.flag || version.integer != 1) fail("array state version " + std::to_string(version.integer) + " is not read (1)");
      }
      return fill_array(target, s[o], s[o + 1], truth(s[o + 2], "the array's is_fortran"), s[o + 3]);
    }
    fail(std::string("BUILD of a ") + kind_name(t.kind) + (t.kind == Kind::Array || t.kind == Kind::Dtype ? " that already has its state" : "") +
         " (only arrays and dtypes take a state)");
  }

  // Data made from the file's bytes (array values, protocol 2's bytes) adds up to at most the
  // file's size: one memoized buffer given to many arrays cannot multiply the memory taken.
  void charge(std::size_t bytes, const char* how) {
    if (bytes > b_.size() - decoded_bytes_) fail(std::string("the pickle decodes more data than the file holds (") + how + ")");
    decoded_bytes_ += bytes;
  }

  // The array of `target` from its shape tuple, dtype, order and data (bytes, or a list for an
  // object array). The element count is checked against the bytes present before anything is
  // allocated, without overflow.
  void fill_array(std::uint32_t target, std::uint32_t shape_id, std::uint32_t dtype_id, bool fortran, std::uint32_t data_id) {
    const Dtype d = expect(dtype_id, Kind::Dtype, "the array's dtype").dtype;
    std::vector<std::int64_t> shape;
    bool empty = false;
    for (const std::uint32_t dim : expect(shape_id, Kind::Tuple, "the array's shape").items) {
      const Node& n = expect(dim, Kind::Int, "a dimension of the shape");
      if (n.flag || n.integer < 0) fail("a negative or huge dimension in the shape");
      shape.push_back(n.integer);
      empty = empty || n.integer == 0;
    }
    if (shape.size() > 64) fail("a shape of more than 64 dimensions");
    std::string text = "(";
    for (const std::int64_t v : shape) text += std::to_string(v) + ",";
    text += ")";
    const Node& data = node(data_id);
    const std::size_t item = static_cast<std::size_t>(d.item_bytes);
    const std::size_t available = d.kind == 'O' ? data.items.size() : data.text.size() / item;
    std::size_t count = empty ? 0 : 1;
    for (std::size_t k = 0; k < shape.size() && !empty; ++k) {
      const auto dim = static_cast<std::uint64_t>(shape[k]);
      if (dim > available || count > available / dim) {
        fail("shape " + text + " has more elements than its data holds (" +
             (d.kind == 'O' ? std::to_string(data.items.size()) + " objects)" : std::to_string(data.text.size()) + " bytes of " + std::to_string(item) + "-byte items)"));
      }
      count *= static_cast<std::size_t>(dim);
    }
    node(target).dtype = d, node(target).flag = true;
    if (d.kind == 'O') {
      std::vector<std::uint32_t> elements = expect(data_id, Kind::List, "an object array's data").items;
      if (elements.size() != count) fail("an object array of shape " + text + " with " + std::to_string(elements.size()) + " elements");
      node(target).items = std::move(elements);
      node(target).integer = -1;
      return;
    }
    const std::string_view raw = expect(data_id, Kind::Bytes, "a numeric array's data").text;
    if (count * item != raw.size())
      fail("shape " + text + " of " + std::to_string(item) + "-byte items needs " + std::to_string(count * item) + " bytes, the data has " + std::to_string(raw.size()));
    charge(raw.size(), "one buffer used again and again");
    npy::Array a;
    a.shape = std::move(shape), a.kind = d.kind, a.item_bytes = d.item_bytes;
    a.values.resize(count);
    for (std::size_t i = 0; i < count; ++i) a.values[i] = element(raw.data() + i * item, d);
    if (fortran && a.shape.size() > 1) a.values = fortran_to_c(a.values, a.shape);
    node(target).integer = static_cast<std::int64_t>(arrays_.size());
    arrays_.push_back(std::move(a));
  }

  double element(const char* p, const Dtype& d) {
    unsigned char b[8];
    const auto n = static_cast<std::size_t>(d.item_bytes);
    for (std::size_t k = 0; k < n; ++k) b[k] = static_cast<unsigned char>(p[d.big_endian ? n - 1 - k : k]);
    std::uint64_t u = 0;
    for (std::size_t k = n; k-- > 0;) u = (u << 8) | b[k];
    constexpr std::uint64_t kExact = std::uint64_t{1} << 53;
    switch (d.kind) {
      case 'f':
        if (n == 4) {
          float f;
          const auto u32 = static_cast<std::uint32_t>(u);
          std::memcpy(&f, &u32, sizeof f);
          return f;
        } else {
          double v;
          std::memcpy(&v, &u, sizeof v);
          return v;
        }
      case 'b': return u != 0 ? 1.0 : 0.0;
      case 'u':
        if (u > kExact) fail("an integer beyond 2^53 (" + std::to_string(u) + ") has no exact double");
        return static_cast<double>(u);
      default: {  // 'i': sign-extend
        if (n < 8 && (u >> (8 * n - 1)) & 1) u |= ~std::uint64_t{0} << (8 * n);
        const auto v = static_cast<std::int64_t>(u);
        if (v > static_cast<std::int64_t>(kExact) || v < -static_cast<std::int64_t>(kExact))
          fail("an integer beyond 2^53 (" + std::to_string(v) + ") has no exact double");
        return static_cast<double>(v);
      }
    }
  }

  static std::vector<double> fortran_to_c(const std::vector<double>& f, const std::vector<std::int64_t>& shape) {
    std::vector<double> c(f.size());
    if (f.empty()) return c;
    const std::size_t nd = shape.size();
    std::vector<std::size_t> stride(nd, 1), index(nd, 0);  // Fortran strides: the first axis varies fastest
    for (std::size_t k = 1; k < nd; ++k) stride[k] = stride[k - 1] * static_cast<std::size_t>(shape[k - 1]);
    std::size_t at = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      c[i] = f[at];
      for (std::size_t k = nd; k-- > 0;) {  // C order: the last axis varies fastest
        ++index[k], at += stride[k];
        if (index[k] < static_cast<std::size_t>(shape[k])) break;
        at -= index[k] * stride[k], index[k] = 0;
      }
    }
    return c;
  }

  // --- the result ----------------------------------------------------------------------------
  Dict to_dict(std::uint32_t root) {
    op_ = '.';
    const Node& r = node(root);
    if (r.kind != Kind::Array || !r.flag || r.dtype.kind != 'O')
      fail(std::string("the pickled object is a ") + kind_name(r.kind) + ", not the 0-d object array np.save writes for a dict");
    if (r.items.size() != 1) fail("the object array holds " + std::to_string(r.items.size()) + " objects, not one dict");
    const Node& d = node(r.items[0]);
    if (d.kind != Kind::Dict) fail(std::string("the object array holds a ") + kind_name(d.kind) + ", not a dict");
    std::map<std::string, std::uint32_t> values;  // Python's dict: a key set again keeps its last value
    for (std::size_t k = 0; k < d.items.size(); k += 2) {
      const Node& key = node(d.items[k]);
      if (key.kind != Kind::Str) fail(std::string("a key of the dict is a ") + kind_name(key.kind) + ", not a string");
      values[std::string(key.text)] = d.items[k + 1];
    }
    Dict out;
    visit_.assign(nodes_.size(), Visit{});
    visit_[r.items[0]].state = Visit::kOnPath;  // the dict is level 1
    std::map<std::int64_t, std::string> taken;  // array index -> the key that got it
    for (const auto& [name, id] : values) {
      const Node& v = node(id);
      if (v.kind != Kind::Array || !v.flag || v.dtype.kind == 'O') {
        check_plain(id, 2, name);
        out.other_keys.push_back(name);
        continue;
      }
      const auto it = taken.find(v.integer);
      if (it == taken.end()) {
        out.arrays[name] = std::move(arrays_[static_cast<std::size_t>(v.integer)]);
        taken.emplace(v.integer, name);
        continue;
      }
      const npy::Array& first = out.arrays.at(it->second);  // one array under two keys: a copy, from the budget
      if (first.values.size() * static_cast<std::size_t>(first.item_bytes) > b_.size() - decoded_bytes_)
        fail_key(name, "the pickle decodes more data than the file holds (one array under many keys)");
      decoded_bytes_ += first.values.size() * static_cast<std::size_t>(first.item_bytes);
      out.arrays[name] = first;
    }
    return out;
  }

  [[noreturn]] void fail_key(const std::string& key, const std::string& why) const { throw InputError(file_, "key " + quote_for_error(key), why); }

  // Checks that a value is plain data and returns its height (0 for a leaf, 1 + the highest child
  // for a container). Each node is checked once (a shared part is not walked again): a container
  // met again while on the path is a cycle; one met again later brings its height, so the deepest
  // level is exact and the C++ recursion never goes deeper than kMaxNesting.
  int check_plain(std::uint32_t id, int level, const std::string& key) {
    const Node& n = node(id);
    switch (n.kind) {
      case Kind::None: case Kind::Bool: case Kind::Int: case Kind::Float: case Kind::Str: case Kind::Bytes: case Kind::Scalar:
        return 0;
      case Kind::Array:
        if (!n.flag) fail_key(key, "an array that never got its state (no BUILD)");
        if (n.dtype.kind == 'O') fail_key(key, "an object array inside the dict (only numeric arrays are read)");
        return 0;
      case Kind::Global: case Kind::Dtype:
        fail_key(key, std::string("a ") + kind_name(n.kind) + " as a value (not plain data)");
      case Kind::List: case Kind::Tuple: case Kind::Dict:
        break;
    }
    Visit& v = visit_[id];
    if (v.state == Visit::kOnPath) fail_key(key, std::string("a recursive ") + kind_name(n.kind) + " (it contains itself through the memo)");
    if (v.state == Visit::kNew) {
      if (level > kMaxNesting) fail_key(key, "containers nested deeper than " + std::to_string(kMaxNesting) + " levels");
      v.state = Visit::kOnPath;
      int highest = 0;
      for (const std::uint32_t child : n.items) highest = std::max(highest, check_plain(child, level + 1, key));
      visit_[id].state = Visit::kDone, visit_[id].height = 1 + highest;
    }
    if (level + visit_[id].height - 1 > kMaxNesting) fail_key(key, "containers nested deeper than " + std::to_string(kMaxNesting) + " levels");
    return visit_[id].height;
  }

  struct Visit {
    enum State : std::uint8_t { kNew, kOnPath, kDone } state = kNew;
    int height = 0;
  };

  std::string_view b_;
  std::size_t pos_;
  const std::string& file_;
  std::size_t op_at_ = 0;
  unsigned char op_ = 0;
  std::deque<Node> nodes_;
  std::deque<std::string> owned_;  // bytes made by _codecs.encode (a deque: their addresses stay)
  std::vector<npy::Array> arrays_;
  std::vector<std::uint32_t> stack_;
  std::vector<std::size_t> marks_;
  std::unordered_map<std::uint64_t, std::uint32_t> memo_;
  std::size_t decoded_bytes_ = 0;  ///< data decoded so far (charge), at most the file's size
  std::vector<Visit> visit_;
};

}  // namespace

Dict parse_npy_dict(std::string_view bytes, const std::string& file) {
  if (bytes.size() > kMaxFileBytes)
    throw InputError(file, "", std::to_string(bytes.size()) + " bytes is over the bound of " + std::to_string(kMaxFileBytes) + " bytes");
  const Header h = read_header(bytes, file);
  return Machine(bytes, h.end, file).run();
}

Dict read_npy_dict(const std::string& path) {
  const std::string data = read_file_at_most(path, kMaxFileBytes, "a .npy dict may have (a real MVP file is a few MB)");
  if (data.empty()) throw InputError(path, "", "empty file (0 bytes; np.save writes at least a header)");
  return parse_npy_dict(data, path);
}

}  // namespace sot::npy

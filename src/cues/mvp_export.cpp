#include "src/cues/mvp_export.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>

#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"

namespace sot::cues {
namespace {

// A minimal pickle (protocol 3) writer: just the opcodes numpy's ndarray and dtype reductions need.
class Pickle {
 public:
  Pickle() { op('\x80'), byte(3); }
  std::string finish() { return op('.'), std::move(out_); }

  Pickle& op(char c) { return out_.push_back(c), *this; }
  Pickle& byte(std::uint8_t b) { return out_.push_back(static_cast<char>(b)), *this; }
  Pickle& u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) byte(static_cast<std::uint8_t>(v >> (8 * i)));
    return *this;
  }
  Pickle& global(const std::string& module, const std::string& name) { return op('c'), raw(module + "\n" + name + "\n"); }
  Pickle& integer(std::int32_t v) {
    if (v >= 0 && v < 256) return op('K'), byte(static_cast<std::uint8_t>(v));
    return op('J'), u32(static_cast<std::uint32_t>(v));
  }
  Pickle& text(const std::string& s) { return op('X'), u32(static_cast<std::uint32_t>(s.size())), raw(s); }
  Pickle& bytes(const std::string& s) { return op('B'), u32(static_cast<std::uint32_t>(s.size())), raw(s); }
  Pickle& none() { return op('N'); }
  Pickle& boolean(bool b) { return op(b ? '\x88' : '\x89'); }
  Pickle& mark() { return op('('); }
  Pickle& tuple() { return op('t'); }  // from the mark
  Pickle& reduce() { return op('R'); }
  Pickle& build() { return op('b'); }

  // dtype(code, False, True) with its state (3, order, None, None, None, -1, -1, flags).
  Pickle& dtype(const std::string& code, const std::string& order, int flags) {
    global("numpy", "dtype").mark().text(code).boolean(false).boolean(true).tuple().reduce();
    mark().integer(3).text(order).none().none().none().integer(-1).integer(-1).integer(flags).tuple();
    return build();
  }
  // _reconstruct(ndarray, (0,), b'b') with its state (1, shape, dtype, False, data).
  template <class Data>
  Pickle& array(const std::vector<std::int32_t>& shape, const std::string& code, const std::string& order, int flags,
                Data&& write_data) {
    global("numpy.core.multiarray", "_reconstruct").global("numpy", "ndarray").mark().integer(0).tuple().bytes("b");
    op('\x87').reduce();  // TUPLE3 of (ndarray, (0,), b'b')
    mark().integer(1).mark();
    for (const auto n : shape) integer(n);
    tuple();
    dtype(code, order, flags).boolean(false);
    write_data(*this);
    tuple();
    return build();
  }

 private:
  Pickle& raw(const std::string& s) { return out_ += s, *this; }
  std::string out_;
};

std::string floats_le(const std::vector<float>& v) {
  std::string s(v.size() * sizeof(float), '\0');
  // x86-64 / aarch64 are little-endian, as '<f4' says. No call for no cues: an empty vector's data()
  // may be null, which memcpy may not be given even for 0 bytes (UBSan in CI found it).
  if (!v.empty()) std::memcpy(s.data(), v.data(), s.size());
  return s;
}

}  // namespace

std::string mvp_npy_bytes(const contracts::Frame& frame, const CueSet& cues, const std::vector<std::string>& classes) {
  const std::size_t nc = classes.size();
  // One-hot and score of every (camera, mask).
  const auto one_hot = [&](int camera, int mask, std::vector<float>& row) {
    const auto it = std::find_if(cues.masks.begin(), cues.masks.end(),
                                 [&](const MaskSummary& m) { return m.camera == camera && m.mask == mask; });
    const auto cls = std::find(classes.begin(), classes.end(), it->label);
    for (std::size_t k = 0; k < nc; ++k) row.push_back(cls != classes.end() && static_cast<std::size_t>(cls - classes.begin()) == k ? 1.0f : 0.0f);
    row.push_back(it->score);
  };
  std::vector<float> virt;
  for (const Cue& c : cues.cues) {
    for (int a = 0; a < 3; ++a) virt.push_back(static_cast<float>(c.lidar_xyz[a]));
    one_hot(c.camera, c.mask, virt);
  }
  std::vector<float> real;
  std::string indices;
  const bool has_intensity = frame.sensor_points.intensity.size() == static_cast<std::size_t>(frame.sensor_points.size());
  for (const ForegroundPoint& p : cues.foreground) {
    for (int a = 0; a < 3; ++a) real.push_back(static_cast<float>(frame.sensor_points.xyz(a, p.scan_index)));
    real.push_back(has_intensity ? frame.sensor_points.intensity[static_cast<std::size_t>(p.scan_index)] : 0.0f);
    one_hot(p.camera, p.mask, real);
    const auto v = static_cast<std::int64_t>(p.scan_index);
    for (int i = 0; i < 8; ++i) indices.push_back(static_cast<char>(static_cast<std::uint64_t>(v) >> (8 * i)));
  }
  const auto M = static_cast<std::int32_t>(cues.cues.size()), K = static_cast<std::int32_t>(cues.foreground.size());
  const auto cols = static_cast<std::int32_t>(nc);

  Pickle pk;
  // The 0-d object array whose one element is the dict.
  pk.array({}, "O8", "|", 63, [&](Pickle& p) {
    p.op(']').op('}').mark();
    p.text("virtual_points").array({M, 4 + cols}, "f4", "<", 0, [&](Pickle& q) { q.bytes(floats_le(virt)); });
    p.text("real_points").array({K, 5 + cols}, "f4", "<", 0, [&](Pickle& q) { q.bytes(floats_le(real)); });
    p.text("real_points_indice").array({K}, "i8", "<", 0, [&](Pickle& q) { q.bytes(indices); });
    p.op('u').op('a');  // SETITEMS, APPEND to the list
  });
  const std::string payload = pk.finish();

  std::string header = "{'descr': '|O', 'fortran_order': False, 'shape': (), }";
  const std::size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header.push_back('\n');
  std::string out("\x93NUMPY\x01\x00", 8);
  out.push_back(static_cast<char>(header.size() & 0xff));
  out.push_back(static_cast<char>(header.size() >> 8));
  return out + header + payload;
}

std::string mvp_path(const std::string& dataroot, const contracts::Frame& frame) {
  return (std::filesystem::path(dataroot) / "samples" / "LIDAR_TOP_VIRTUAL" /
          (std::filesystem::path(frame.lidar_path).filename().string() + ".pkl.npy"))
      .string();
}

void write_mvp_file(const std::string& dataroot, const contracts::Frame& frame, const CueSet& cues,
                    const std::vector<std::string>& classes) {
  const std::string path = mvp_path(dataroot, frame);
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  if (ec) throw InputError(path, "", "cannot create the folder: " + ec.message());
  write_file_atomically(path, mvp_npy_bytes(frame, cues, classes));
}

}  // namespace sot::cues

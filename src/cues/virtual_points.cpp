#include "src/cues/virtual_points.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>

#include "src/contracts/protocol.hpp"
#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/npy_dict.hpp"

namespace sot::cues {

namespace fs = std::filesystem;

std::string VirtualPoints::name() const {
  if (kind == Kind::generated) return "generated";
  return folder.empty() ? "mvp" : "mvp:" + folder;
}

VirtualPoints VirtualPoints::parse(const std::string& text, const std::string& where) {
  VirtualPoints v;
  if (text == "generated") return v;
  if (text == "mvp") {
    v.kind = Kind::files;
    return v;
  }
  if (text.rfind("mvp:", 0) == 0) {
    v.kind = Kind::files;
    v.folder = text.substr(4);
    if (v.folder.empty()) throw InputError("", where, "expected a folder after \"mvp:\"");
    std::error_code ec;
    if (!fs::is_directory(v.folder, ec))
      throw InputError(v.folder, where, "mvp: needs the folder of the .pkl.npy virtual-point files (not found or not a folder)");
    return v;
  }
  throw InputError("", where, "expected generated, mvp or mvp:DIR, got " + quote_for_error(text));
}

std::string virtual_points_file(const VirtualPoints& source, const contracts::Frame& frame) {
  const fs::path scan(frame.lidar_path);
  const std::string name = scan.filename().string() + ".pkl.npy";
  if (!source.folder.empty()) return (fs::path(source.folder) / name).string();
  return (scan.parent_path().parent_path() / "LIDAR_TOP_VIRTUAL" / name).string();
}

namespace {

// The (class, score) groups of a file's rows: one "mask" each, in order of first appearance.
struct Groups {
  std::map<std::pair<int, std::uint32_t>, int> index;
  CueSet* set = nullptr;
  const std::vector<std::string>* classes = nullptr;

  int of(int cls, float score) {
    std::uint32_t bits = 0;
    std::memcpy(&bits, &score, sizeof bits);
    const auto [it, fresh] = index.try_emplace({cls, bits}, static_cast<int>(index.size()));
    if (fresh) {
      MaskSummary m;
      m.camera = -1;
      m.mask = it->second;
      m.label = cls < 0 ? std::string() : (*classes)[static_cast<std::size_t>(cls)];
      m.score = score;
      set->masks.push_back(m);
    }
    return it->second;
  }
};

// One row of a (rows, 4 + classes + extra) array: its class (-1: none) and score, checked.
struct Row {
  int cls = -1;
  float score = 0;
};

Row read_row(const npy::Array& a, std::size_t r, std::size_t first_hot, std::size_t classes, const std::string& file,
             const std::string& key) {
  const std::size_t cols = static_cast<std::size_t>(a.shape[1]);
  const double* v = a.values.data() + r * cols;
  const std::string where = key + " row " + std::to_string(r);
  for (std::size_t c = 0; c < cols; ++c)
    if (!std::isfinite(v[c])) throw InputError(file, where, "column " + std::to_string(c) + " is not a finite number");
  Row row;
  for (std::size_t k = 0; k < classes; ++k) {
    const double h = v[first_hot + k];
    if (h != 0.0 && h != 1.0)
      throw InputError(file, where, "one-hot column " + std::to_string(first_hot + k) + " is " + std::to_string(h) + ", not 0 or 1");
    if (h == 1.0) {
      if (row.cls >= 0) throw InputError(file, where, "the one-hot names two classes");
      row.cls = static_cast<int>(k);
    }
  }
  row.score = static_cast<float>(v[first_hot + classes]);
  return row;
}

const npy::Array* points_array(const npy::Dict& d, const std::string& key, std::size_t cols, const std::string& file) {
  const auto it = d.arrays.find(key);
  if (it == d.arrays.end()) return nullptr;
  const npy::Array& a = it->second;
  if (a.kind != 'f') throw InputError(file, key, "expected a float array (float32 or float64)");
  if (a.shape.size() == 1 && a.shape[0] == 0) return &a;  // an empty array saved without its columns
  if (a.shape.size() != 2 || static_cast<std::size_t>(a.shape[1]) != cols)
    throw InputError(file, key, "expected shape (N, " + std::to_string(cols) + ")");
  return &a;
}

std::size_t rows_of(const npy::Array& a) { return a.shape.size() == 2 ? static_cast<std::size_t>(a.shape[0]) : 0; }

}  // namespace

std::optional<CueSet> read_virtual_points(const contracts::Frame& frame, const VirtualPoints& source) {
  const std::string file = virtual_points_file(source, frame);
  std::error_code ec;
  if (!fs::exists(file, ec)) {
    if (source.missing_none) return std::nullopt;
    throw InputError(file, "scan " + frame.lidar_token.str() + " (" + fs::path(frame.lidar_path).filename().string() + ")",
                     "no virtual-point file for this scan");
  }
  // A pipe or device under a scan's name would block or stream: only a regular file is read (a
  // directory gets the reader's own error).
  if (!fs::is_regular_file(file, ec) && !fs::is_directory(file, ec))
    throw InputError(file, "scan " + frame.lidar_token.str(), "not a regular file (a pipe or a device?)");
  const npy::Dict d = npy::read_npy_dict(file);
  const std::vector<std::string>& classes = contracts::protocol_names().segmentor_classes;
  const std::size_t nc = classes.size();
  const npy::Array* virt = points_array(d, "virtual_points", 4 + nc, file);
  if (!virt) throw InputError(file, "virtual_points", "missing: the file has no virtual_points array");
  const npy::Array* real = points_array(d, "real_points", 5 + nc, file);
  const auto idx_it = d.arrays.find("real_points_indice");
  const npy::Array* idx = idx_it == d.arrays.end() ? nullptr : &idx_it->second;
  if ((real == nullptr) != (idx == nullptr))
    throw InputError(file, real ? "real_points_indice" : "real_points", "missing: real_points and real_points_indice come together");
  if (idx && (idx->kind == 'f' || idx->kind == 'b' || idx->shape.size() != 1 || static_cast<std::size_t>(idx->shape[0]) != rows_of(*real)))
    throw InputError(file, "real_points_indice", "expected an integer array of shape (" + std::to_string(rows_of(*real)) + ",), one per real point");

  CueSet set;
  Groups groups{{}, &set, &classes};
  const Transform lidar2global = frame.lidar2global();
  for (std::size_t r = 0; r < rows_of(*virt); ++r) {
    const Row row = read_row(*virt, r, 3, nc, file, "virtual_points");
    if (row.score < source.min_score) continue;
    const double* v = virt->values.data() + r * (4 + nc);
    Cue c;
    c.lidar_xyz = Eigen::Vector3d(v[0], v[1], v[2]);  // float32 files: exactly the file's values
    c.global_xyz = lidar2global * c.lidar_xyz;
    c.camera = -1;
    c.mask = groups.of(row.cls, row.score);
    c.source_point = -1;
    c.px = c.py = -1;
    set.cues.push_back(c);
    ++set.masks[static_cast<std::size_t>(c.mask)].cues;
  }
  const auto scan_size = static_cast<std::int64_t>(frame.sensor_points.size());
  for (std::size_t r = 0; real && r < rows_of(*real); ++r) {
    const Row row = read_row(*real, r, 4, nc, file, "real_points");
    if (row.score < source.min_score) continue;
    const double i = idx->values[r];
    if (i < 0 || (scan_size > 0 && i >= static_cast<double>(scan_size)))
      throw InputError(file, "real_points_indice[" + std::to_string(r) + "]",
                       "index " + std::to_string(static_cast<long long>(i)) + " is outside the scan (" + std::to_string(scan_size) +
                           " points): the file is not of this scan");
    ForegroundPoint p;
    p.scan_index = static_cast<int>(i);
    p.camera = -1;
    p.mask = groups.of(row.cls, row.score);
    set.foreground.push_back(p);
    ++set.masks[static_cast<std::size_t>(p.mask)].lidar_points;
  }
  return set;
}

Hash128 virtual_points_fingerprint(const contracts::Frame& frame, const VirtualPoints& source) {
  ContentHash h;
  h.add_string("virtual points").add_string(source.name()).add_u64(source.missing_none ? 1 : 0).add_double(source.min_score);
  const std::string file = virtual_points_file(source, frame);
  std::error_code ec;
  if (!fs::exists(file, ec)) return h.add_string("missing").digest();
  if (!fs::is_regular_file(file, ec)) return h.add_string("not a regular file").digest();  // read_virtual_points names it
  try {
    h.add_string(read_file_at_most(file, npy::kMaxFileBytes, "a .npy dict may have"));
  } catch (const InputError&) {
    h.add_string("unreadable");  // read_virtual_points names the problem
  }
  return h.digest();
}

}  // namespace sot::cues

#include "src/core/point_cloud.hpp"

#include <cmath>
#include <cstring>

#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"

namespace sot {

PointCloud PointCloud::transformed(const Transform& T) const {
  PointCloud out;
  out.xyz = (T.linear() * xyz).colwise() + T.translation();
  out.intensity = intensity;
  out.ring = ring;
  return out;
}

PointCloud PointCloud::select(const std::vector<int>& indices) const {
  PointCloud out;
  out.xyz.resize(3, static_cast<Eigen::Index>(indices.size()));
  const bool has_i = !intensity.empty(), has_r = !ring.empty();
  for (std::size_t k = 0; k < indices.size(); ++k) {
    out.xyz.col(static_cast<Eigen::Index>(k)) = xyz.col(indices[k]);
    if (has_i) out.intensity.push_back(intensity[indices[k]]);
    if (has_r) out.ring.push_back(ring[indices[k]]);
  }
  return out;
}

void PointCloud::append(const PointCloud& other) {
  const Eigen::Index n = size();
  const bool keep_i = (!intensity.empty() || n == 0) && !other.intensity.empty();
  const bool keep_r = (!ring.empty() || n == 0) && !other.ring.empty();
  Eigen::Matrix3Xd merged(3, n + other.size());
  merged << xyz, other.xyz;
  xyz = std::move(merged);
  if (keep_i) intensity.insert(intensity.end(), other.intensity.begin(), other.intensity.end());
  else intensity.clear();
  if (keep_r) ring.insert(ring.end(), other.ring.begin(), other.ring.end());
  else ring.clear();
}

PointCloud read_pcd_bin(const std::string& path) { return parse_pcd_bin(read_file(path), path); }

PointCloud parse_pcd_bin(std::string_view bytes, const std::string& path) {
  if (bytes.empty()) throw InputError(path, "", "empty .pcd.bin (0 bytes; a LiDAR scan always has points)");
  if (bytes.size() % kPcdBinPointBytes != 0) {
    throw InputError(path, "", "corrupt .pcd.bin: " + std::to_string(bytes.size()) +
                                   " bytes is not a multiple of 20 (5 float32 per point)");
  }
  const std::size_t n = bytes.size() / kPcdBinPointBytes;
  PointCloud cloud;
  cloud.xyz.resize(3, static_cast<Eigen::Index>(n));
  cloud.intensity.resize(n);
  cloud.ring.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    float p[5];
    std::memcpy(p, bytes.data() + i * kPcdBinPointBytes, kPcdBinPointBytes);  // little-endian host
    for (int k = 0; k < 5; ++k) {
      if (!std::isfinite(p[k])) {
        throw InputError(path, "point " + std::to_string(i), "non-finite value in field " + std::to_string(k));
      }
    }
    cloud.xyz.col(static_cast<Eigen::Index>(i)) << p[0], p[1], p[2];
    cloud.intensity[i] = p[3];
    cloud.ring[i] = p[4];
  }
  return cloud;
}

void write_pcd_bin(const std::string& path, const PointCloud& cloud) {
  const std::size_t n = static_cast<std::size_t>(cloud.size());
  std::vector<float> raw(n * 5, 0.0f);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) raw[5 * i + k] = static_cast<float>(cloud.xyz(k, static_cast<Eigen::Index>(i)));
    if (!cloud.intensity.empty()) raw[5 * i + 3] = cloud.intensity[i];
    if (!cloud.ring.empty()) raw[5 * i + 4] = cloud.ring[i];
    for (int k = 0; k < 5; ++k) {
      if (!std::isfinite(raw[5 * i + k])) throw InputError(path, "point " + std::to_string(i), "non-finite value to write");
    }
  }
  write_file_atomically(path, std::string_view(reinterpret_cast<const char*>(raw.data()), raw.size() * sizeof(float)));
}

}  // namespace sot

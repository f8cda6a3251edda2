#pragma once
// LiDAR point clouds and the nuScenes `.pcd.bin` format: little-endian float32 x 5 per point
// (x, y, z, intensity 0..255, ring index 0..31), in the sensor frame.
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "src/core/transform.hpp"

namespace sot {

struct PointCloud {
  Eigen::Matrix3Xd xyz;          ///< 3 x N coordinates [m], in whatever frame the cloud is in
  std::vector<float> intensity;  ///< N values, 0..255 (empty for clouds without it, e.g. cues)
  std::vector<float> ring;       ///< N ring indices, 0 = lowest beam (empty when unknown)

  Eigen::Index size() const { return xyz.cols(); }
  /// The same points in another frame (intensity and ring kept): p' = T * p.
  PointCloud transformed(const Transform& T) const;
  /// The points at the given indices, in that order.
  PointCloud select(const std::vector<int>& indices) const;
  /// Appends other's points; attributes are kept only when both clouds have them.
  void append(const PointCloud& other);
};

/// Bytes per point in a `.pcd.bin` file.
inline constexpr std::size_t kPcdBinPointBytes = 5 * sizeof(float);

/// Reads a `.pcd.bin` file. Throws InputError naming the file when it cannot be read (or is a
/// directory), when it is empty (a real scan always has points), when its size is not a multiple
/// of 20 bytes (giving the byte count) or when a value is not finite (giving the point index).
PointCloud read_pcd_bin(const std::string& path);
/// The same from the file's bytes; `path` names the source in errors.
PointCloud parse_pcd_bin(std::string_view bytes, const std::string& path);

/// Writes a `.pcd.bin` file atomically (temporary file, then rename). Points without intensity or
/// ring get 0. Throws InputError when a value is not finite or the file cannot be written.
void write_pcd_bin(const std::string& path, const PointCloud& cloud);

}  // namespace sot

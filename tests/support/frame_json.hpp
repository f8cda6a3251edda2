#pragma once
// Reading tests/data/real-frame/frame.json. The file was written by Python and holds bare NaN
// literals (unknown velocities); JSON has none, so they are read as null. No field the tests and
// benchmarks use is NaN.
#include <fstream>
#include <iterator>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace sot::testing {

inline nlohmann::json read_frame_json(const std::string& path) {
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (std::size_t p = text.find("NaN"); p != std::string::npos; p = text.find("NaN", p)) text.replace(p, 3, "null");
  return nlohmann::json::parse(text);
}

/// A 4x4 row-major matrix given as nested lists.
inline Eigen::Matrix4d json_matrix4(const nlohmann::json& j) {
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = j.at(r).at(c).get<double>();
  return m;
}

}  // namespace sot::testing

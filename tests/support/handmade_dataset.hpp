#pragma once
// The hand-written devkit dataset of tests/data/handmade (its README gives every expected answer),
// opened once per test process.
#include <string>

#include "datasets/nuscenes/dataset.hpp"

namespace sot::testing {

inline const std::string& handmade_root() {
  static const std::string root = std::string(SOTBENCH_TEST_DATA) + "/handmade";
  return root;
}

inline const nuscenes::Dataset& handmade_dataset() {
  static const nuscenes::Dataset d = nuscenes::Dataset::open(handmade_root(), "v1.0-handmade");
  return d;
}

}  // namespace sot::testing

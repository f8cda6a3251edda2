// libFuzzer target: the `.pcd.bin` point-cloud reader (sot::parse_pcd_bin). Bad input must end
// as sot::InputError; anything else (a crash, another exception, a sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "src/core/error.hpp"
#include "src/core/point_cloud.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const sot::PointCloud cloud = sot::parse_pcd_bin(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.pcd.bin");
    if (cloud.size() == 0 || static_cast<std::size_t>(cloud.size()) * sot::kPcdBinPointBytes != size) __builtin_trap();
  } catch (const sot::InputError&) {
  }
  return 0;
}

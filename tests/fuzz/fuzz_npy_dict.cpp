// libFuzzer target: the reader of np.save'd dicts (sot::npy::parse_npy_dict), the MVP / MVCTrack
// virtual-point files. Bad input must end as sot::InputError; anything else (a crash, another
// exception, a sanitizer report, a result that breaks the reader's promises) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "src/core/error.hpp"
#include "src/core/npy_dict.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const sot::npy::Dict d = sot::npy::parse_npy_dict(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.npy");
    for (const auto& [key, a] : d.arrays) {
      // Every element is there in C order, and never more data than the file held.
      if (a.size() != a.values.size() || a.values.size() * static_cast<std::size_t>(a.item_bytes) > size) __builtin_trap();
      if (a.kind != 'f' && a.kind != 'i' && a.kind != 'u' && a.kind != 'b') __builtin_trap();
    }
  } catch (const sot::InputError&) {
  }
  return 0;
}

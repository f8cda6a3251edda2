// libFuzzer target: instance-mask files (sot::masks::read_mask_file). Bad input must end as
// sot::InputError; anything else (a crash, another exception, a sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>

#include "src/core/error.hpp"
#include "src/masks/mask_file.hpp"
#include "tests/fuzz/fuzz_input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static sot::fuzz::InputFile file("fuzz_mask_file");
  try {
    sot::masks::read_mask_file(file.set(data, size));
  } catch (const sot::InputError&) {
  }
  return 0;
}

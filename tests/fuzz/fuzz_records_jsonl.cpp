// libFuzzer target: the JSON-lines tracker-record reader (src/contracts/records.hpp). Any input
// must either parse or throw sot::InputError; anything else (a crash, another exception, a
// sanitizer report) is a bug. Seed corpus: tests/fuzz/corpus/fuzz_records_jsonl/.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "src/contracts/records.hpp"
#include "src/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)sot::contracts::parse_records_jsonl(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.jsonl", "fuzz");
  } catch (const sot::InputError&) {
  }
  return 0;
}

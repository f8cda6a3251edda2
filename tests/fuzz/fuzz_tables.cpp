// libFuzzer target: the nuScenes table reader (load_tables: chunking, parsing, link resolution
// and the consistency checks). The first input byte picks the table that is replaced by the rest
// of the input in a copy of tests/data/handmade; the second picks the chunk size (moving the
// chunk boundaries). Bad input must end as sot::InputError; anything else is a bug.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "datasets/nuscenes/tables_io.hpp"
#include "src/core/error.hpp"

namespace {

namespace fs = std::filesystem;

constexpr const char* kTables[] = {"log",      "scene",     "sample",     "sensor",    "calibrated_sensor", "ego_pose",
                                   "sample_data", "category", "attribute", "visibility", "instance",        "sample_annotation"};
constexpr const char* kVersion = "v1.0-handmade";

/// A copy of the hand-written tables, removed when the fuzzer exits.
struct Dataroot {
  fs::path dir = fs::temp_directory_path() / ("sotbench_fuzz_tables_" + std::to_string(::getpid()));
  Dataroot() {
    fs::remove_all(dir);
    fs::create_directories(dir / kVersion);
    fs::copy(fs::path(SOTBENCH_TEST_DATA) / "handmade" / kVersion, dir / kVersion);
  }
  ~Dataroot() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

const fs::path& dataroot() {
  static const Dataroot root;
  return root.dir;
}

void write(const fs::path& path, const char* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(size));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const std::size_t table = data[0] % std::size(kTables);
  const fs::path file = dataroot() / kVersion / (std::string(kTables[table]) + ".json");
  const fs::path original = fs::path(SOTBENCH_TEST_DATA) / "handmade" / kVersion / file.filename();
  write(file, reinterpret_cast<const char*>(data + 2), size - 2);
  sot::nuscenes::LoadOptions options;
  options.threads = 1;
  options.chunk_bytes = std::size_t{64} << (data[1] % 12);  // 64 B .. 128 kB
  try {
    sot::nuscenes::load_tables(dataroot().string(), kVersion, options);
  } catch (const sot::InputError&) {
  }
  fs::copy_file(original, file, fs::copy_options::overwrite_existing);
  return 0;
}

#include "src/app/cache_note.hpp"

#include <cstdio>
#include <iostream>

#include "src/core/cache.hpp"
#include "src/core/error.hpp"

namespace sot::app {

std::string format_bytes(std::uintmax_t bytes) {
  if (bytes < 1000) return std::to_string(bytes) + " bytes";
  const char* units[] = {"kB", "MB", "GB", "TB"};
  double value = static_cast<double>(bytes) / 1000.0;
  int unit = 0;
  while (value >= 999.95 && unit < 3) {  // 999,999 bytes is "1.0 MB", not "1000.0 kB"
    value /= 1000.0;
    ++unit;
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.1f %s", value, units[unit]);
  return text;
}

std::string format_entries(std::size_t n) { return std::to_string(n) + (n == 1 ? " entry" : " entries"); }

void note_other_programs_entries(const std::string& folder, const std::string& what) {
  try {
    const CacheUse use = cache_use(folder);
    if (use.other_entries == 0) return;
    std::cerr << "sotbench: note: the " << what << " " << folder << " holds " << format_entries(use.other_entries) << " ("
              << format_bytes(use.other_bytes)
              << ") of other programs (another build, the Python module), which this one cannot read; `sotbench cache --prune "
              << folder << "` removes them\n";
  } catch (const std::exception&) {  // a note never ends the run
  }
}

}  // namespace sot::app

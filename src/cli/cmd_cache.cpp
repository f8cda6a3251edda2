// `sotbench cache DIR... [--prune]`: what a cue or track cache folder holds, this build's entries
// and the others' (another build's or the Python module's, which this program never reads: the
// program's identity is part of every key, src/core/cache.hpp), and with --prune the others removed.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "src/cli/command.hpp"
#include "src/app/cache_note.hpp"
#include "src/core/cache.hpp"

namespace {

struct CacheOptions {
  std::vector<std::string> folders;
  bool prune = false;
};

void run(const CacheOptions& o) {
  for (const std::string& folder : o.folders) {
    if (o.prune) {
      const sot::CacheUse use = sot::prune_cache(folder);
      std::cout << folder << ": removed " << sot::app::format_entries(use.other_entries) << " of other programs (" << sot::app::format_bytes(use.other_bytes)
                << "); kept this build's " << sot::app::format_entries(use.entries) << " (" << sot::app::format_bytes(use.bytes) << ")\n";
    } else {
      const sot::CacheUse use = sot::cache_use(folder);
      std::cout << folder << ": this build " << sot::app::format_entries(use.entries) << " (" << sot::app::format_bytes(use.bytes) << "); other programs "
                << sot::app::format_entries(use.other_entries) << " (" << sot::app::format_bytes(use.other_bytes) << ")"
                << (use.other_entries > 0 ? ", which `sotbench cache --prune` removes" : "") << "\n";
    }
  }
}

const sot::cli::Command kCache{
    "cache", "What cue and track cache folders hold (this build's entries, other programs'); --prune removes the others'",
    [](CLI::App& sub) {
      auto o = std::make_shared<CacheOptions>();
      sub.add_option("folders", o->folders, "cache folders (run's --cue-cache or --track-cache, cues' --cache)")->required();
      sub.add_flag("--prune", o->prune,
                   "remove the entries this build cannot read (another build's, the Python module's), and the folders that "
                   "leaves empty; other files stay");
      sub.callback([o] { run(*o); });
    }};

}  // namespace

sot::cli::Command sot::cli::cmd_cache() { return kCache; }

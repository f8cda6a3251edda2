#pragma once
// What a command says of a cache folder that holds entries it cannot read: a rebuilt program never
// reads an older build's entries (its identity is in every key), and nothing evicts them, so a
// folder used across builds grows until `sotbench cache --prune` removes them.
#include <cstddef>
#include <cstdint>
#include <string>

namespace sot::app {

/// "512 bytes", "3.4 kB", "12.0 MB", "53.1 GB" (powers of 1000).
std::string format_bytes(std::uintmax_t bytes);
/// "1 entry", "3600 entries".
std::string format_entries(std::size_t n);

/// One line on stderr when `folder` holds entries of other programs ("sotbench: note: ..."), with
/// their size and the command that removes them; nothing otherwise. `what` names the cache
/// ("cue cache"). Never throws (a folder that cannot be read is said nothing of).
void note_other_programs_entries(const std::string& folder, const std::string& what);

}  // namespace sot::app

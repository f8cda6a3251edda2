#pragma once
// The identity of the running program, part of the cue cache's and the track cache's keys: a
// rebuilt program (or an upgraded shared library) never reads entries an older one wrote, since
// either may compute differently.
#include "src/core/content_hash.hpp"

namespace sot {

/// A hash of /proc/self/exe's bytes and of the path, size and mtime_ns of every file-backed shared
/// object in /proc/self/maps, every module of the program loaded first (src/core/modules.hpp:
/// the learned trackers' module and libtorch count even in a run without a learned tracker). program_identity() computes it once per process (thread-safe);
/// compute_program_identity() every call (for the benchmark). InputError when /proc/self/exe
/// cannot be read.
Hash128 compute_program_identity();
const Hash128& program_identity();

}  // namespace sot

#pragma once
// Parts of the program built as their own shared object and loaded only when first used. The
// learned trackers are one (`sotbench_learned`): they need libtorch, whose 287 shared libraries
// cost every command 0.5 s and 150 MB at start-up when linked into the program itself, although
// only `run` with a learned tracker and `train` use them.
//
// A module's file is lib<name>.so, looked up beside the running executable first (a program copied
// together with its modules), then beside the shared object holding this code (the Python module
// of src/python, installed with its modules), then in the build tree that built this program (the
// test programs, which live in other folders of it). Modules are never unloaded.
#include <string>
#include <string_view>
#include <vector>

#include "src/core/error.hpp"

namespace sot::modules {

/// The modules this build has (compile-time list; empty in a build without libtorch).
const std::vector<std::string>& built();
/// The file of module `name` ("sotbench_learned" -> ".../libsotbench_learned.so"), or "" when it
/// is found in neither place.
std::string file(std::string_view name);
/// The address of `symbol` in module `name`, loading the module on first use (thread-safe).
/// InputError naming the file (or the places looked in) when it is missing or cannot be loaded.
void* symbol(std::string_view name, const char* symbol_name);
/// Loads every built module that can be loaded, ignoring those that cannot (for the program
/// identity, which must not depend on which modules a command happened to use first).
void load_all();

/// The table of functions `Table` that module `name` exports as `extern "C" const Table* entry()`,
/// loaded on first use. A table carries `version` and its type `Table::kVersion`; a module of
/// another build (another version) is refused: InputError naming the file, `entry` and `what`.
template <class Table>
const Table& table(std::string_view name, const char* entry, const char* what) {
  using Entry = const Table* (*)();
  const Table* t = reinterpret_cast<Entry>(symbol(name, entry))();
  if (t == nullptr || t->version != Table::kVersion)
    throw InputError(file(name), entry,
                     std::string("the module is of another sotbench build (") + what + " version " +
                         std::to_string(t == nullptr ? 0 : t->version) + ", this program's " + std::to_string(Table::kVersion) +
                         "): rebuild");
  return *t;
}

}  // namespace sot::modules

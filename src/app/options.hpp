#pragma once
// The checks every command and the Python module apply to what they are given: the flag an error
// names, the limit of --threads, the one output guard (the command-line options themselves are
// src/cli's, cli_options.hpp).
#include <cstdint>
#include <string>
#include <vector>

#include "src/core/error.hpp"

namespace sot::app {

/// Calls `f` and gives an InputError it throws that names neither a file nor a place `option` as
/// its place: library errors name no command-line flag, the command that calls adds its own
/// (an empty cache folder name -> "--track-cache: empty track cache folder name").
template <class F>
decltype(auto) naming_option(const std::string& option, F&& f) {
  try {
    return f();
  } catch (const InputError& e) {
    if (!e.file().empty() || !e.where().empty()) throw;
    throw InputError("", option, e.problem());
  }
}

/// Largest accepted --threads (a TBB arena beyond a few thousand threads crashes; no machine this
/// harness targets has more cores).
inline constexpr int kMaxThreads = 1024;

/// Something a command reads, which none of its outputs may be or lie inside.
struct ReadInput {
  std::string what;  ///< as the error names it: "the dataset", "--config", "--predictions"
  std::string path;  ///< a file or folder ("" = not given, nothing to guard)
};

/// The one check of an output path that every command applies before it writes (folders are then
/// staged or refused when not empty, files replaced atomically: src/core): throws InputError
/// naming `option` when the path is empty ("" is not the current folder), or is, or lies inside,
/// one of the command's inputs (symbolic links followed): a command never writes into its
/// dataset, its config or the files it reads (the one exception, `cues --export mvp`, writes the
/// released code's files into the dataroot by design and does not call this for them).
void check_output_path(const std::string& option, const std::string& path, const std::vector<ReadInput>& inputs = {});

/// What an output file holds, so that an existing file is written over only when it is an earlier
/// output of the same kind: a PNG over a PNG, a JPEG over a JPEG, a JSON summary over a JSON
/// object holding the same command's `json_key`; an empty file too. `any`: appended to or
/// replaced whatever it holds (a log).
struct OutputKind {
  enum Format { any, png, jpeg, json } format = any;
  std::string json_key;  ///< for json: a top-level key only this command's summary has
  static OutputKind image_of(const std::string& path);  ///< jpeg for *.jpg / *.jpeg, else png
};

/// check_output_path for an output file: also refuses a directory (and with it an existing
/// directory's name given for a file), and an existing file that is not of `kind` (one the
/// program did not write: a config, a user's notes).
void check_output_file(const std::string& option, const std::string& path, const std::vector<ReadInput>& inputs = {},
                       const OutputKind& kind = {});

/// Whether `path` is `folder` or below it, after making both absolute and following the
/// symbolic links of the parts that exist.
bool is_inside(const std::string& path, const std::string& folder);

}  // namespace sot::app

#pragma once
// Command-line options that several commands share, each checked in one place: a bad value is a
// usage error (one line naming the option, exit code 2), never a crash or a silent change.
#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

#include "src/app/dataset_options.hpp"
#include "src/app/options.hpp"
#include "src/cues/virtual_points.hpp"

namespace sot::cli {

/// --threads N: 0 = all hardware threads, 1..kMaxThreads; anything else is rejected.
CLI::Option* add_threads_option(CLI::App& sub, int& threads, const std::string& help);

/// --seed S: a decimal integer 0..2^64-1; a sign, other characters or overflow are rejected
/// (the plain integer parse would wrap "-1" to 2^64-1).
CLI::Option* add_seed_option(CLI::App& sub, std::uint64_t& seed, const std::string& help);

/// Checks a number option: lo..hi (CLI::Range), then a finite number and nothing after it
/// (CLI::Range lets "nan" through, every comparison with NaN being false). Returns `option`.
CLI::Option* check_finite_range(CLI::Option* option, double lo, double hi);

/// Gives every option of `sub` that takes a value (and every positional argument) a check that
/// refuses an empty value: an option left out keeps its default, an option given must say
/// something (`--out ''` is not the config's output folder, `--resolution ''` not the native size).
/// main() applies it to every command, so no command treats "" as "not given".
void reject_empty_values(CLI::App& sub);

/// --dataroot and --version of the data (required or not; the version defaults to o.version).
void add_dataroot_options(CLI::App& sub, app::DatasetOptions& o, bool dataroot_required = true);
/// --dataroot and --version that override, when given, the dataset named in `what` ("the config's
/// dataset", "the run's run.json"): the commands that read a config or a run folder.
void add_dataset_override_options(CLI::App& sub, std::string& dataroot, std::string& version, const std::string& what);
/// Adds the options to `sub`; `o.categories` holds the command's default categories.
void add_dataset_options(CLI::App& sub, app::DatasetOptions& o);
/// The same without --categories: the commands over every keyframe of a selection (cues, stats,
/// cue-quality), whose annotations are all counted. `dataroot_required` false: the command checks
/// it itself (`cues --print-config` needs no dataset).
void add_keyframe_options(CLI::App& sub, app::DatasetOptions& o, bool dataroot_required = true);

/// Where a command's cues come from: --virtual-points generated | mvp | mvp:DIR, with
/// --virtual-points-missing error | none and --virtual-points-min-score S for files.
struct VirtualPointsOptions {
  std::string source = "generated";
  std::string missing = "error";
  double min_score = 0.0;
};
void add_virtual_points_options(CLI::App& sub, VirtualPointsOptions& o);
/// The source, checked once the command line is parsed: with virtual points from files, every
/// option of `generator_options` that was given (e.g. --lambda, --masks) is a usage error naming it
/// (the files hold the cues as their generator made them); without, the two file options are.
cues::VirtualPoints checked_virtual_points(const CLI::App& sub, const VirtualPointsOptions& o,
                                           const std::vector<std::string>& generator_options);

}  // namespace sot::cli

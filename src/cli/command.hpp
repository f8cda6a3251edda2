#pragma once
// The subcommands of the `sotbench` program, one `cmd_*.cpp` each, listed once and explicitly in
// command.cpp (as the trackers are in their registry): `sotbench --help` and `sotbench info` show
// them in that order. A new command is a new cmd_*.cpp, its line in CMakeLists.txt, its
// declaration below and its entry in command.cpp's list.
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace sot::cli {

struct Command {
  std::string name;
  std::string help;
  /// Adds the subcommand's options to `sub` and sets its callback (which does the work).
  std::function<void(CLI::App& sub)> setup;
};

/// Every command, in the order of the list in command.cpp. Throws std::logic_error on a duplicate
/// name (a programming error, found by every test that starts the program).
const std::vector<Command>& commands();

// One function per command file, defined there.
Command cmd_cache();
Command cmd_config();
Command cmd_cue_quality();
Command cmd_cues();
Command cmd_eval();
Command cmd_generate();
Command cmd_info();
Command cmd_merge();
Command cmd_plan();
Command cmd_render_cues();
Command cmd_render_tracklets();
Command cmd_run();
Command cmd_slurm();
Command cmd_stats();
Command cmd_trackers();
Command cmd_tracklets();
Command cmd_train();

}  // namespace sot::cli

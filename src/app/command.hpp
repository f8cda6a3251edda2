#pragma once
// Subcommands of the `sotbench` program register themselves by name (small_gicp's factory habit):
// each `cmd_*.cpp` file in this folder defines one static RegisterCommand, and `sotbench --help`
// lists every registered name. Duplicate names are rejected at start-up.
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace sot::app {

struct Command {
  std::string name;
  std::string help;
  /// Adds the subcommand's options to `sub` and sets its callback (which does the work).
  std::function<void(CLI::App& sub)> setup;
};

/// The registry, in a function-local static. Throws std::logic_error on a duplicate name.
std::vector<Command>& commands();
void register_command(Command command);

struct RegisterCommand {
  RegisterCommand(std::string name, std::string help, std::function<void(CLI::App&)> setup) {
    register_command({std::move(name), std::move(help), std::move(setup)});
  }
};

}  // namespace sot::app

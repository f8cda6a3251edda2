#include "src/app/command.hpp"

#include <stdexcept>

namespace sot::app {

std::vector<Command>& commands() {
  static std::vector<Command> registry;
  return registry;
}

void register_command(Command command) {
  for (const auto& c : commands()) {
    if (c.name == command.name) throw std::logic_error("duplicate sotbench command '" + command.name + "'");
  }
  commands().push_back(std::move(command));
}

}  // namespace sot::app

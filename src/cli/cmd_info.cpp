// `sotbench info`: what this build is and which commands it has.
#include <iostream>

#include "src/cli/command.hpp"

namespace {
const sot::cli::Command kInfo{"info", "Print the build and the registered commands", [](CLI::App& sub) {
  sub.callback([] {
    std::cout << "sotbench 0.1.0 (C++20)\ncommands:";
    for (const auto& c : sot::cli::commands()) std::cout << " " << c.name;
    std::cout << "\n";
  });
}};
}  // namespace

sot::cli::Command sot::cli::cmd_info() { return kInfo; }

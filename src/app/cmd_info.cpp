// `sotbench info`: what this build is and which commands it has.
#include <iostream>

#include "src/app/command.hpp"

namespace {
const sot::app::RegisterCommand kInfo("info", "Print the build and the registered commands", [](CLI::App& sub) {
  sub.callback([] {
    std::cout << "sotbench 0.1.0 (C++20)\ncommands:";
    for (const auto& c : sot::app::commands()) std::cout << " " << c.name;
    std::cout << "\n";
  });
});
}  // namespace

// sotbench: evaluation and benchmarking harness for 3D single-object tracking on nuScenes.
#include <algorithm>
#include <exception>
#include <iostream>

#include "src/app/command.hpp"
#include "src/core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"sotbench: 3D single-object tracking evaluation on nuScenes (MVCTrack reproduction)"};
  app.set_version_flag("--version", "sotbench 0.1.0");
  app.require_subcommand(1);
  try {
    auto& cmds = sot::app::commands();
    std::sort(cmds.begin(), cmds.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
    for (const auto& c : cmds) {
      CLI::App* sub = app.add_subcommand(c.name, c.help);
      c.setup(*sub);
    }
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const sot::InputError& e) {
    std::cerr << "sotbench: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sotbench: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

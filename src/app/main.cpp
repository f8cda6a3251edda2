// sotbench: evaluation and benchmarking harness for 3D single-object tracking on nuScenes.
#include <pthread.h>
#include <signal.h>

#include <algorithm>
#include <exception>
#include <iostream>
#include <string_view>
#include <thread>

#include "src/app/command.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/interrupt_cleanup.hpp"

namespace {

// SIGINT, SIGTERM and SIGHUP are blocked in every thread and taken by one thread that removes the
// temporary files and staging folders of unfinished outputs, then dies of the same signal.
void handle_interrupts_in_a_thread() {
  sigset_t set;
  sigemptyset(&set);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&set, s);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);  // inherited by every thread started later (TBB's)
  std::thread([set] {
    int sig = 0;
    if (sigwait(&set, &sig) != 0) return;
    sot::remove_registered_paths();
    signal(sig, SIG_DFL);
    sigset_t one;
    sigemptyset(&one);
    sigaddset(&one, sig);
    pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
    raise(sig);
  }).detach();
}

// A parser message on one bounded line (it may echo a long or binary argument).
std::string one_line(const std::string& message) {
  constexpr std::size_t kMax = 300;
  const bool plain = message.size() <= kMax && std::none_of(message.begin(), message.end(), [](char c) {
                       return static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
                     });
  return plain ? message : sot::quote_for_error(message, kMax);
}

int usage_error(const std::string& message) {
  std::cerr << "sotbench: error: " << message << " (see sotbench --help)\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  handle_interrupts_in_a_thread();
  CLI::App app{"sotbench: 3D single-object tracking evaluation on nuScenes (MVCTrack reproduction)"};
  app.set_version_flag("--version", "sotbench 0.1.0");
  app.require_subcommand(1);
  try {
    auto& cmds = sot::app::commands();
    std::sort(cmds.begin(), cmds.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
    // The first word that is not an option must name a command (before --help is looked at, so
    // `sotbench nosuch --help` is an error too).
    if (argc > 1 && argv[1][0] != '-') {
      const std::string_view word = argv[1];
      const bool known = std::any_of(cmds.begin(), cmds.end(), [&](const auto& c) { return c.name == word; });
      if (!known) {
        std::string names;
        for (const auto& c : cmds) names += (names.empty() ? "" : ", ") + c.name;
        return usage_error("unknown command " + sot::quote_for_error(word) + " (commands: " + names + ")");
      }
    }
    for (const auto& c : cmds) {
      CLI::App* sub = app.add_subcommand(c.name, c.help);
      c.setup(*sub);
    }
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return usage_error(one_line(e.what()));
  } catch (const sot::InputError& e) {
    std::cerr << "sotbench: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sotbench: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

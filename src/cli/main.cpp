// sotbench: evaluation and benchmarking harness for 3D single-object tracking on nuScenes.
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <exception>
#include <iostream>
#include <string_view>
#include <thread>

#include "src/cli/cli_options.hpp"
#include "src/cli/command.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/interrupt_cleanup.hpp"

namespace {

// SIGINT, SIGTERM and SIGHUP end the program after one thread has removed the temporary files and
// staging folders of unfinished outputs; the program then dies of the same signal. The signals are
// blocked in every thread this program starts (the mask is inherited, so worker system calls are
// never interrupted) and caught by a handler in the one thread that leaves them unblocked. Threads
// that libraries start before main (a threaded OpenBLAS does) have them unblocked too: the handler
// runs wherever the signal lands, so it never meets the default action, which would kill the
// process before the cleanup. The handler only writes the signal number to a pipe.
int interrupt_pipe[2] = {-1, -1};

extern "C" void on_interrupt(int sig) {
  const int saved = errno;
  const unsigned char byte = static_cast<unsigned char>(sig);
  [[maybe_unused]] const ssize_t n = ::write(interrupt_pipe[1], &byte, 1);
  errno = saved;
}

void handle_interrupts_in_a_thread() {
  if (::pipe2(interrupt_pipe, O_CLOEXEC) != 0) return;  // no cleanup on interrupt, as without this
  sigset_t set;
  sigemptyset(&set);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&set, s);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);  // inherited by every thread started later (TBB's)
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  action.sa_flags = SA_RESTART;
  sigfillset(&action.sa_mask);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaction(s, &action, nullptr);
  std::thread([set] {
    pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
    unsigned char byte = 0;
    ssize_t n = 0;
    do n = ::read(interrupt_pipe[0], &byte, 1);
    while (n < 0 && errno == EINTR);
    if (n != 1) return;
    const int sig = byte;
    sot::remove_registered_paths();
    signal(sig, SIG_DFL);
    raise(sig);  // this thread has it unblocked: the program dies of it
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
    const auto& cmds = sot::cli::commands();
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
      sot::cli::reject_empty_values(*sub);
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

#include "src/app/progress_line.hpp"

#include <unistd.h>

#include <cstdio>

namespace sot::app {

ProgressLine::ProgressLine(double period_s)
    : tty_(::isatty(STDERR_FILENO) != 0), period_s_(period_s), start_(std::chrono::steady_clock::now()), last_(start_) {}

void ProgressLine::update(bool done, const std::function<std::string()>& text) {
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard lock(mutex_);
  const double since = std::chrono::duration<double>(now - last_).count();
  if (finished_ || (!done && since < (tty_ ? 0.25 : period_s_))) return;  // nothing after the last line
  last_ = now;
  finished_ = done;
  const std::string line = text();
  std::fprintf(stderr, "%s%s%s", tty_ ? "\r" : "", line.c_str(), tty_ && !done ? "   " : "\n");
  std::fflush(stderr);
}

double ProgressLine::seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

}  // namespace sot::app

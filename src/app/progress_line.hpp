#pragma once
// The one progress line of every long command (run, cues, stats, cue-quality, train): on a terminal
// it is rewritten in place (\r) at most every 0.25 s; into a file or a pipe (a log) it is a new
// line at most every `period_s`, so a log holds readable lines rather than one line of \r updates.
// The last update (done) always prints and ends the line.
#include <chrono>
#include <functional>
#include <mutex>
#include <string>

namespace sot::app {

class ProgressLine {
 public:
  explicit ProgressLine(double period_s = 10.0);
  /// Prints text() when an update is due, or when `done`. Thread-safe; text() runs under the lock.
  void update(bool done, const std::function<std::string()>& text);
  /// Seconds since the line was made.
  double seconds() const;

 private:
  bool tty_;
  double period_s_;
  std::chrono::steady_clock::time_point start_, last_;
  bool finished_ = false;
  std::mutex mutex_;
};

}  // namespace sot::app

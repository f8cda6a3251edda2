#pragma once
// Runs a shell command in a test and captures its exit code and combined output.
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace sot::testing {

struct CommandResult {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr
};

#ifdef SOTBENCH_BINARY
/// The sotbench program under test (defined for the CLI test programs).
inline const std::string kBin = SOTBENCH_BINARY;
#endif

/// Writes `text` to `path` (plain write; tests make their own scratch files).
inline void spit(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return;
  std::fwrite(text.data(), 1, text.size(), f);
  std::fclose(f);
}

inline CommandResult run_command(const std::string& command) {
  CommandResult r;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace sot::testing

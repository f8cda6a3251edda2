#pragma once
// Shared by the external-tracker tests: hand-made frames (a cluster of points that moves), client
// scripts written into a scratch folder, the Python interpreters on this machine, and the check
// that no child process is left behind.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "src/contracts/frame.hpp"
#include "src/core/token.hpp"
#include "src/trackers/external/external_tracker.hpp"

namespace sot::testing {

/// Frame t of a synthetic scene: `cluster` points on a 2 x 4 m car footprint centred at
/// (10 + 0.5 t, 5, 1) (heading along x), a ring of ground points around it at z = 0.05, and
/// `cues` cue points at the car centre.
inline contracts::Frame moving_cluster_frame(int t, int cluster = 60, int cues = 0) {
  contracts::Frame f;
  f.sample_token = make_token("external-test-sample", static_cast<std::uint64_t>(t));
  f.lidar_token = make_token("external-test-lidar", static_cast<std::uint64_t>(t));
  f.timestamp = 1000000 + 500000LL * t;
  const Eigen::Vector3d c(10.0 + 0.5 * t, 5.0, 1.0);
  const int ground = 40;
  f.points.xyz.resize(3, cluster + ground + cues);
  int k = 0;
  for (int i = 0; i < cluster; ++i) {  // a deterministic spread over the footprint, z 0.4..1.6
    const double u = (i % 10) / 9.0 - 0.5, v = ((i / 10) % 6) / 5.0 - 0.5, w = (i % 7) / 6.0 - 0.5;
    f.points.xyz.col(k++) = c + Eigen::Vector3d(3.6 * u, 1.6 * v, 1.2 * w);
  }
  for (int i = 0; i < ground; ++i) {
    const double a = 2 * 3.14159265358979 * i / ground;
    f.points.xyz.col(k++) = Eigen::Vector3d(c.x() + 8 * std::cos(a), c.y() + 8 * std::sin(a), 0.05);
  }
  for (int i = 0; i < cues; ++i) f.points.xyz.col(k++) = c;
  f.source.assign(static_cast<std::size_t>(cluster + ground), contracts::PointSource::raw);
  f.source.resize(static_cast<std::size_t>(cluster + ground + cues), contracts::PointSource::cue);
  return f;
}

/// The ground-truth box of moving_cluster_frame(t) (w 2, l 4, h 1.6, yaw 0).
inline Box moving_cluster_box(int t) { return Box::from_yaw({10.0 + 0.5 * t, 5.0, 1.0}, {2.0, 4.0, 1.6}, 0.0); }

inline contracts::FirstBox moving_cluster_first() {
  return {make_token("external-test-instance", 1), "Car", make_token("external-test-sample", 0), moving_cluster_box(0)};
}

/// Writes an executable script.
inline std::string write_script(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  ::chmod(path.c_str(), 0755);
  return path;
}

/// A Python 3 interpreter that runs: /usr/bin/python3 (Debian's, started directly), else the
/// python3 in PATH; "" when there is none.
inline std::string python3() {
  static const std::string found = [] {
    for (const std::string p : {"/usr/bin/python3", "python3"})
      if (std::system((p + " -c pass >/dev/null 2>&1").c_str()) == 0) return p;
    return std::string();
  }();
  return found;
}

/// A Python 3 interpreter that imports torch ("" when none does): Debian's python3-torch is in
/// /usr/bin/python3, which a python3 earlier in PATH may not be.
inline std::string python3_with_torch() {
  static const std::string found = [] {
    for (const std::string p : {"/usr/bin/python3", "python3"})
      if (std::system((p + " -c 'import torch' >/dev/null 2>&1").c_str()) == 0) return p;
    return std::string();
  }();
  return found;
}

/// True when this process has no child at all, running or zombie.
inline bool no_children() { return ::waitpid(-1, nullptr, WNOHANG) == -1 && errno == ECHILD; }

/// True when no live process of process group `pgid` is left within 2 s (SIGKILL is delivered
/// asynchronously). A killed grandchild is re-parented to PID 1, which may leave it a zombie for a
/// while: zombies (state Z in /proc/PID/stat) are dead and do not count.
inline bool group_gone(pid_t pgid) {
  if (pgid <= 0) return false;
  for (int attempt = 0; attempt < 200; ++attempt) {
    bool alive = false;
    for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
      std::ifstream stat(entry.path() / "stat");
      std::string text;
      if (!stat || !std::getline(stat, text)) continue;
      const auto close = text.rfind(')');  // "pid (comm) state ppid pgrp ..."
      if (close == std::string::npos) continue;
      std::istringstream rest(text.substr(close + 1));
      char state = 0;
      long ppid = 0, pgrp = 0;
      rest >> state >> ppid >> pgrp;
      if (pgrp == pgid && state != 'Z') alive = true;
    }
    if (!alive) return true;
    ::usleep(10000);
  }
  return false;
}

}  // namespace sot::testing

#include "src/app/slurm.hpp"

#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string_view>
#include <iostream>

#include "src/app/options.hpp"
#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/staged_folder.hpp"
#include "src/runner/run_folder.hpp"

extern char** environ;

namespace sot::app {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxShards = 100000;  // as runner::Shard::parse

// A word for the shell: single-quoted, a quote inside written as '\''. Any byte passes through.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string absolute(const std::string& path) { return fs::absolute(path).lexically_normal().string(); }

// Slurm's own spellings, checked here so that sbatch never sees a value it would reject or read
// differently once the array already runs.
// No std::regex here: GCC 12's <regex> trips -Wmaybe-uninitialized in the sanitizer build.
bool digits(std::string_view s, std::size_t most) {
  return !s.empty() && s.size() <= most && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> parts;
  for (std::size_t at = 0;;) {
    const std::size_t next = s.find(sep, at);
    parts.push_back(s.substr(at, next == std::string_view::npos ? std::string_view::npos : next - at));
    if (next == std::string_view::npos) return parts;
    at = next + 1;
  }
}

// Slurm's forms: MINUTES, MINUTES:SECONDS, HOURS:MINUTES:SECONDS, DAYS-HOURS,
// DAYS-HOURS:MINUTES, DAYS-HOURS:MINUTES:SECONDS (or UNLIMITED), above zero.
bool is_slurm_time(const std::string& t) {
  if (t == "UNLIMITED" || t == "INFINITE" || t == "unlimited" || t == "infinite") return true;
  const std::size_t dash = t.find('-');
  const std::string_view clock = dash == std::string::npos ? std::string_view(t) : std::string_view(t).substr(dash + 1);
  if (dash != std::string::npos && !digits(std::string_view(t).substr(0, dash), 4)) return false;
  const std::vector<std::string_view> parts = split(clock, ':');
  if (parts.size() > 3) return false;
  for (std::size_t i = 0; i < parts.size(); ++i)
    if (!digits(parts[i], i == 0 && dash == std::string::npos ? 6 : 2)) return false;
  return std::any_of(t.begin(), t.end(), [](char c) { return c >= '1' && c <= '9'; });  // not all zero
}

bool is_slurm_memory(const std::string& m) {  // [1-9][0-9]{0,11}, then K, M, G or T or nothing
  std::string_view v(m);
  if (!v.empty() && std::string_view("KMGT").find(v.back()) != std::string_view::npos) v.remove_suffix(1);
  return digits(v, 12) && v.front() != '0';
}

bool plain_name(std::string_view s, std::string_view extra, std::size_t most) {
  return !s.empty() && s.size() <= most && std::all_of(s.begin(), s.end(), [&](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || extra.find(c) != std::string_view::npos;
  });
}

// A path that goes into an #SBATCH line: sbatch reads it between double quotes and replaces %
// patterns (%j, %A, %a) in it, so a quote, a backslash, a % or a control byte would change it.
void check_sbatch_path(const std::string& option, const std::string& path) {
  for (unsigned char c : path)
    if (c == '"' || c == '\\' || c == '%' || c < 0x20 || c == 0x7f)
      throw InputError("", option, quote_for_error(path) + ": Slurm log paths cannot hold a double quote, backslash, % or control byte "
                                                           "(the logs go to the folder's slurm/; choose another folder name)");
}

// The run's options as `sotbench run` spells them, every value quoted (the array's and the merge's
// command lines share the dataset overrides and --threads).
std::string dataset_args(const RunRequest& r) {
  std::string a;
  if (!r.dataroot.empty()) a += " --dataroot " + shell_quote(r.dataroot);
  if (!r.version.empty()) a += " --version " + shell_quote(r.version);
  return a;
}

int threads_of(const SlurmRequest& r) {
  if (r.run.threads > 0) return r.run.threads;
  return r.cpus_per_task > 0 ? r.cpus_per_task : 1;
}

int cpus_of(const SlurmRequest& r) { return r.cpus_per_task > 0 ? r.cpus_per_task : threads_of(r); }

std::string job_name_of(const SlurmRequest& r) {
  if (!r.job_name.empty()) return r.job_name;
  return "sotbench-" + fs::path(r.run.config).stem().string();
}

std::string resource_lines(const SlurmRequest& r) {
  std::string s;
  if (!r.partition.empty()) s += "#SBATCH --partition=" + r.partition + "\n";
  if (!r.time.empty()) s += "#SBATCH --time=" + r.time + "\n";
  if (!r.mem.empty()) s += "#SBATCH --mem=" + r.mem + "\n";
  return s;
}

// The output of a child program, and how it ended.
struct ChildResult {
  std::string out, err;
  int status = 0;  ///< waitpid's
};

// Runs argv[0] (searched in PATH when it has no slash) with its own argv: no shell reads them.
ChildResult run_program(const std::vector<std::string>& argv, const std::string& option) {
  int out_pipe[2], err_pipe[2];
  if (::pipe(out_pipe) != 0) throw InputError("", option, std::string("cannot make a pipe: ") + std::strerror(errno));
  if (::pipe(err_pipe) != 0) {
    ::close(out_pipe[0]);
    ::close(out_pipe[1]);
    throw InputError("", option, std::string("cannot make a pipe: ") + std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], 2);
  posix_spawn_file_actions_addclose(&actions, out_pipe[0]);
  posix_spawn_file_actions_addclose(&actions, err_pipe[0]);
  posix_spawn_file_actions_addclose(&actions, out_pipe[1]);
  posix_spawn_file_actions_addclose(&actions, err_pipe[1]);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = ::posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  if (spawned != 0) {
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    throw InputError("", option, "cannot run " + quote_for_error(argv[0]) + ": " + std::strerror(spawned));
  }
  ChildResult result;
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&result.out, &result.err};
  int open_fds = 2;
  while (open_fds > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || fds[i].revents == 0) continue;
      char buffer[4096];
      const ssize_t n = ::read(fds[i].fd, buffer, sizeof buffer);
      if (n > 0) {
        if (sinks[i]->size() < (1u << 20)) sinks[i]->append(buffer, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  for (pollfd& f : fds)
    if (f.fd >= 0) ::close(f.fd);
  while (::waitpid(pid, &result.status, 0) < 0 && errno == EINTR) {
  }
  return result;
}

// Whether `program` can be started: a path that is an executable file, or a name found in PATH.
bool can_run(const std::string& program) {
  if (program.find('/') != std::string::npos) return ::access(program.c_str(), X_OK) == 0 && !fs::is_directory(program);
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  std::size_t from = 0;
  while (from <= dirs.size()) {
    const std::size_t to = std::min(dirs.find(':', from), dirs.size());
    const std::string dir = dirs.substr(from, to - from);
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + program;
    std::error_code ec;
    if (::access(candidate.c_str(), X_OK) == 0 && !fs::is_directory(candidate, ec)) return true;
    from = to + 1;
  }
  return false;
}

std::string one_line(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  std::replace(text.begin(), text.end(), '\n', ' ');
  return quote_for_error(text, 300);
}

// `sbatch --parsable ARGS SCRIPT`: the job id it prints ("ID" or "ID;CLUSTER").
std::string submit(const SlurmRequest& r, std::vector<std::string> args, const std::string& script, const std::string& what,
                   const std::string& submitted_before, const std::string& log_pattern = "") {
  std::vector<std::string> argv{r.sbatch, "--parsable"};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.push_back(script);
  const ChildResult c = run_program(argv, "--sbatch");
  const std::string first = c.out.substr(0, c.out.find_first_of(";\n"));
  const bool has_id = !first.empty() && std::all_of(first.begin(), first.end(), [](unsigned char ch) { return std::isdigit(ch); });
  const std::string note = submitted_before.empty() ? "" : " (" + submitted_before + ")";
  if (!has_id) {
    std::string how = WIFEXITED(c.status) ? "exit code " + std::to_string(WEXITSTATUS(c.status)) : "killed by a signal";
    throw InputError(script, "--sbatch", r.sbatch + " did not submit the " + what + " (" + how + "): " + one_line(c.err.empty() ? c.out : c.err) + note);
  }
  if (!(WIFEXITED(c.status) && WEXITSTATUS(c.status) == 0)) {  // submitted, then it failed: --wait's job outcome
    std::string how = WIFEXITED(c.status) ? "exit code " + std::to_string(WEXITSTATUS(c.status)) : "killed by a signal";
    std::string log = log_pattern;
    if (const auto at = log.find("%j"); at != std::string::npos) log.replace(at, 2, first);
    throw InputError(script, "--sbatch", "the " + what + " " + first + " failed (" + how + ")" + (log.empty() ? "" : ": see its log " + log));
  }
  return first;
}

}  // namespace

void check_slurm_options(const SlurmRequest& r) {
  if (r.shards < 1 || r.shards > kMaxShards)
    throw InputError("", "--shards", std::to_string(r.shards) + " is not in 1.." + std::to_string(kMaxShards) + " (the array's tasks, one shard each)");
  if (r.cpus_per_task < 0 || r.cpus_per_task > kMaxThreads)
    throw InputError("", "--cpus-per-task", std::to_string(r.cpus_per_task) + " is not in 1.." + std::to_string(kMaxThreads));
  if (!r.time.empty() && !is_slurm_time(r.time))
    throw InputError("", "--time", quote_for_error(r.time) +
                                       " is not a Slurm time limit above zero (MINUTES, MINUTES:SECONDS, HOURS:MINUTES:SECONDS, DAYS-HOURS, "
                                       "DAYS-HOURS:MINUTES, DAYS-HOURS:MINUTES:SECONDS or UNLIMITED)");
  if (!r.mem.empty() && !is_slurm_memory(r.mem))
    throw InputError("", "--mem", quote_for_error(r.mem) + " is not a Slurm memory size above zero (an integer with K, M, G or T, e.g. 8G; no unit: megabytes)");
  const auto partition_names = [](const std::string& p) {
    const std::vector<std::string_view> names = split(p, ',');
    return std::all_of(names.begin(), names.end(), [](std::string_view n) { return plain_name(n, "_.-", 1000); });
  };
  if (!r.partition.empty() && !partition_names(r.partition))
    throw InputError("", "--partition", quote_for_error(r.partition) + " is not a partition name (letters, digits, '_', '.', '-'; several separated by commas)");
  if (!r.job_name.empty() && !plain_name(r.job_name, "_.+:@=-", 200))
    throw InputError("", "--job-name", quote_for_error(r.job_name) + " is not a job name of letters, digits and _ . + - : @ = (at most 200)");
  if (r.sbatch.empty()) throw InputError("", "--sbatch", "empty program name");
  if (r.program.empty() || !fs::path(r.program).is_absolute()) throw InputError("", "program", "the sotbench binary's absolute path is not known");
}

std::string merged_folder(const SlurmRequest& r) { return r.merged.empty() ? absolute(r.run.out) + "/merged" : r.merged; }

SlurmScripts slurm_scripts(const SlurmRequest& r) {
  SlurmScripts s;
  const std::string out = absolute(r.run.out);
  s.folder = out + "/slurm";
  s.array_path = s.folder + "/array.sh";
  s.merge_path = s.folder + "/merge.sh";
  const std::string n = std::to_string(r.shards), name = job_name_of(r), threads = std::to_string(threads_of(r));
  const std::string cwd = fs::current_path().string();
  // The run's options beyond the shard: as given (relative paths mean what they meant here: the
  // scripts first go to this working folder), so run.json is byte for byte an unsharded run's.
  std::string run_args = " --config " + shell_quote(absolute(r.run.config)) + dataset_args(r.run) + " --threads " + threads;
  if (r.run.masks_given) run_args += " --masks " + shell_quote(r.run.masks);
  if (!r.run.cue_cache.empty()) run_args += " --cue-cache " + shell_quote(r.run.cue_cache);
  if (r.run.track_cache_given) run_args += " --track-cache " + shell_quote(r.run.track_cache);
  if (r.run.strict) run_args += " --strict";
  s.array = "#!/bin/bash\n"
            "# Written by `sotbench slurm`: task i of this array runs shard i/" + n + " of the experiment into\n"
            "# " + out + "/shard-i. --resume: a requeued or resubmitted task continues its shard.\n"
            "#SBATCH --job-name=" + name + "\n"
            "#SBATCH --array=0-" + std::to_string(r.shards - 1) + "\n"
            "#SBATCH --requeue\n"
            "#SBATCH --open-mode=append\n"
            "#SBATCH --output=\"" + s.folder + "/run-%A_%a.out\"\n"
            "#SBATCH --cpus-per-task=" + std::to_string(cpus_of(r)) + "\n" + resource_lines(r) +
            "set -euo pipefail\n"
            "i=${SLURM_ARRAY_TASK_ID:?this script is a Slurm array task: submit it with sbatch}\n"
            "cd " + shell_quote(cwd) + "\n"
            "exec " + shell_quote(r.program) + " run" + run_args + " --shard \"$i/" + n + "\" --out " + shell_quote(out + "/shard-") +
            "\"$i\" --resume\n";
  std::string shards;
  for (int i = 0; i < r.shards; ++i) shards += " " + shell_quote(out + "/shard-" + std::to_string(i));
  s.merge = "#!/bin/bash\n"
            "# Written by `sotbench slurm`: after every task of the array has ended (sbatch\n"
            "# --dependency=afterany:ARRAY), the " + n + " shard folders merged into " + merged_folder(r) + ";\n"
            "# a shard left unfinished fails the merge, naming it, and leaves no merged folder.\n"
            "#SBATCH --job-name=" + name + "-merge\n"
            "#SBATCH --output=\"" + s.folder + "/merge-%j.out\"\n"
            "#SBATCH --cpus-per-task=" + std::to_string(cpus_of(r)) + "\n" + resource_lines(r) +
            "set -euo pipefail\n"
            "cd " + shell_quote(cwd) + "\n"
            "exec " + shell_quote(r.program) + " merge" + shards + " --out " + shell_quote(merged_folder(r)) + dataset_args(r.run) +
            " --threads " + threads + (r.run.paper ? " --paper" : "") + "\n";
  return s;
}

SlurmSubmission slurm_command(const SlurmRequest& r) {
  check_slurm_options(r);
  const std::string out = r.run.out;
  if (out.empty()) throw InputError("", "--out", "empty path (give a folder name)");
  check_sbatch_path("--out", absolute(out));
  {  // the submission's folder: new or empty (its shards, logs and merged run are this run's only)
    ReplacePolicy policy;
    policy.hint = "slurm writes into a new or empty --out";
    check_output_folder(out, policy);
  }
  if (!r.merged.empty()) {  // beside the submission's folder, never inside it (its shards are merged into it)
    const fs::path merged = fs::weakly_canonical(absolute(r.merged)), folder = fs::weakly_canonical(absolute(out));
    const auto [end, rest] = std::mismatch(folder.begin(), folder.end(), merged.begin(), merged.end());
    if (end == folder.end())
      throw InputError("", "--merged", quote_for_error(r.merged) + " is inside --out " + quote_for_error(out) +
                                           " (its default, <out>/merged, is: give a folder beside it)");
    check_sbatch_path("--merged", absolute(r.merged));
    ReplacePolicy policy;
    policy.hint = "merge writes into a new or empty --merged";
    check_output_folder(r.merged, policy);
  }
  if (!r.dry_run && !can_run(r.sbatch))
    throw InputError("", "--sbatch", "cannot run " + quote_for_error(r.sbatch) + ": no such program in PATH (is Slurm installed?)");
  // The run as task 0 would check it: config, overrides, outputs, trackers, caches, dataset.
  RunRequest run = r.run;
  run.out = (fs::path(out) / "shard-0").string();
  run.shard = "0/" + std::to_string(r.shards);
  run.progress = false;
  const std::size_t tracklets = check_run_request(run);
  if (tracklets < static_cast<std::size_t>(r.shards))
    throw InputError(r.run.config, "--shards", std::to_string(r.shards) + " shards for " + std::to_string(tracklets) +
                                                   " tracklets: a shard would be empty (at most " + std::to_string(tracklets) + ")");
  SlurmSubmission result;
  result.scripts = slurm_scripts(r);
  const SlurmScripts& s = result.scripts;
  if (r.dry_run) {
    std::cout << "# " << s.array_path << "\n" << s.array << "\n# " << s.merge_path << "\n" << s.merge
              << "\n# dry run: nothing written, nothing submitted; without --dry-run: sbatch --parsable " << s.array_path
              << ", then sbatch --parsable --dependency=afterany:<array job> " << s.merge_path << "\n";
    return result;
  }
  std::error_code ec;
  const bool out_existed = fs::exists(out, ec);
  // Nothing submitted yet: a failure takes the scripts (and a folder made for them) back, so the
  // same --out can be given again.
  const auto take_back = [&] {
    fs::remove_all(s.folder, ec);
    if (!out_existed) fs::remove(out, ec);
  };
  try {
    write_file_atomically(s.array_path, s.array);
    write_file_atomically(s.merge_path, s.merge);
    fs::permissions(s.array_path, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec, fs::perm_options::add, ec);
    fs::permissions(s.merge_path, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec, fs::perm_options::add, ec);
    result.array_job = submit(r, {}, s.array_path, "array job", "");
  } catch (...) {
    take_back();
    throw;
  }
  std::vector<std::string> merge_args{"--dependency=afterany:" + result.array_job};
  if (r.wait) merge_args.push_back("--wait");
  if (r.wait)
    std::cout << "array job " << result.array_job << " (" << r.shards << " task" << (r.shards == 1 ? "" : "s") << ", logs " << s.folder
              << "/run-" << result.array_job << "_<task>.out); waiting for the merge job" << std::endl;
  result.merge_job = submit(r, merge_args, s.merge_path, "merge job",
                            "array job " + result.array_job + " was submitted: cancel it with scancel " + result.array_job +
                                " or merge its shards yourself with sbatch --dependency=afterany:" + result.array_job + " " + s.merge_path,
                            s.folder + "/merge-%j.out");
  std::cout << "array job " << result.array_job << " (" << r.shards << " task" << (r.shards == 1 ? "" : "s") << "), merge job "
            << result.merge_job << (r.wait ? " done" : "") << "; merged run: " << absolute(merged_folder(r)) << " (log " << s.folder
            << "/merge-" << result.merge_job << ".out)" << std::endl;
  return result;
}

}  // namespace sot::app

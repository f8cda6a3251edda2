#pragma once
// The bad-input catalogue: each case prepares a scratch copy of a dataset, runs the
// `sotbench` binary and checks the exit code and a substring of its output (and, for errors, that
// the output is one line). Any file tests/cli/catalogue_*.cpp adds cases with one static
// AddCases object, so a new command or a new bad input is one entry in a list.
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace sot::catalogue {

namespace fs = std::filesystem;

/// The scratch folder of one case: `dir`, and `root`, a copy of the case's dataset (hard links;
/// every edit below replaces a file by a new one, so the original data is never changed).
struct Workspace {
  fs::path dir;          ///< empty scratch folder of the case
  fs::path root;         ///< dataroot copy ("" when the case uses no dataset)
  std::string version;   ///< the dataset's version folder name

  fs::path table_path(const std::string& table) const { return root / version / (table + ".json"); }
  nlohmann::json table(const std::string& table) const;
  void set_table(const std::string& table, const nlohmann::json& records) const;
  /// Edits one record field: records[index][field] = value.
  void set_field(const std::string& table, std::size_t index, const std::string& field, const nlohmann::json& value) const;
  /// Replaces the first occurrence of `from` by `to` in a file (fails the test if absent).
  void replace_text(const fs::path& file, const std::string& from, const std::string& to) const;
  /// Writes bytes to a file (atomically: a hard-linked original is not touched).
  void write(const fs::path& file, const std::string& bytes) const;
  /// A predictions file (JSON lines) that repeats the ground truth of every tracklet frame.
  std::string gt_predictions(const std::string& name) const;
};

struct Case {
  Case(std::string name_, std::string dataset_, std::function<void(const Workspace&)> prepare_, std::string args_,
       int exit_code_, std::string message_, bool one_line_ = true, std::string pipe_in_ = "", bool unprivileged_ = false)
      : name(std::move(name_)), dataset(std::move(dataset_)), prepare(std::move(prepare_)), args(std::move(args_)),
        exit_code(exit_code_), message(std::move(message_)), one_line(one_line_), pipe_in(std::move(pipe_in_)),
        unprivileged(unprivileged_) {}

  std::string name;     ///< test name: letters, digits and '_'
  std::string dataset;  ///< "tiny" (generated, seed 1), "handmade" (tests/data) or "" (none)
  std::function<void(const Workspace&)> prepare;  ///< edits of the copy (may be empty)
  /// sotbench arguments; {root}, {version} and {dir} are replaced by the workspace's values.
  std::string args;
  int exit_code = 2;
  /// Expected substring of stdout + stderr ({root}, {dir} replaced too); "{...}" stands for any
  /// text between two parts that must appear in this order (e.g. a token between file and field).
  std::string message;
  /// Errors are one line; set false for cases whose output is longer (e.g. a successful run).
  bool one_line = true;
  /// When set, this file is piped into the program's stdin (`cat FILE | sotbench ...`).
  std::string pipe_in;
  /// Run as an unprivileged user (setpriv) when the test runs as root, so permissions apply.
  bool unprivileged = false;
  /// No error output longer than this: long values must be cut in messages [bytes].
  std::size_t max_output = 2000;
};

std::vector<Case>& cases();
/// Test names show the case's name, not its bytes.
void PrintTo(const Case& c, std::ostream* os);

struct AddCases {
  explicit AddCases(std::vector<Case> list);
};

/// Setup writing `{dir}/e.json`: an experiment config over the case's dataset (kalman only, cues
/// off: no scan is read), with `extra` members merged in (null removes a member).
inline std::function<void(const Workspace&)> kalman_experiment(const std::string& extra) {
  return [extra](const Workspace& w) {
    nlohmann::json j = {{"dataset", {{"dataroot", w.root.string()}, {"version", w.version}}},
                        {"split", "all"},
                        {"trackers", nlohmann::json::array({{{"name", "kalman"}}})}};
    j.merge_patch(nlohmann::json::parse(extra));
    w.write(w.dir / "e.json", j.dump());
  };
}

}  // namespace sot::catalogue

#pragma once
// Output folders that show one run only: a run writes into a temporary sibling
// `<target>.partial-<pid>` and swaps it into place at the end (one atomic rename exchange, then
// the previous contents are removed). A run that fails or is interrupted removes its sibling
// (interrupt_cleanup.hpp); a sibling left by SIGKILL is removed by the next run on the same
// target. So the target holds either the old complete output or the new one, never a mix.
#include <functional>
#include <memory>
#include <string>

#include "src/core/interrupt_cleanup.hpp"

namespace sot {

/// What may already be at the target.
struct ReplacePolicy {
  /// Replace a non-empty folder whatever it holds (e.g. `generate --replace`).
  bool replace_any = false;
  /// Names of entries a previous run of the same kind writes: a folder that holds only such
  /// entries is replaced (e.g. eval's report files). Empty: only an empty folder is replaced.
  std::function<bool(const std::string& name)> owned;
  /// Appended to the "not empty" error (e.g. "pass --replace to replace it whole").
  std::string hint;
};

/// Checks that `target` can receive a run's output without creating anything: it is not empty
/// as a name, it is a folder (or does not exist yet) that the policy allows to replace, and its
/// parent can be written. Throws InputError naming the target and the problem.
void check_output_folder(const std::string& target, const ReplacePolicy& policy);

class StagedFolder {
 public:
  /// check_output_folder, then creates the empty staging sibling (parents as needed).
  StagedFolder(const std::string& target, ReplacePolicy policy);
  /// Removes the staging folder unless commit() succeeded.
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  /// Where the run writes.
  const std::string& staging() const { return staging_; }
  const std::string& target() const { return target_; }
  /// Checks the target again (something may have appeared meanwhile), then puts the staging
  /// folder in its place and removes what was there.
  void commit();

 private:
  std::string target_, staging_;
  ReplacePolicy policy_;
  std::unique_ptr<CleanupOnInterrupt> cleanup_;
  bool committed_ = false;
};

}  // namespace sot

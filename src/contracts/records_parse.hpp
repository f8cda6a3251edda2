#pragma once
// Internals shared by the JSON-lines and CSV record readers (not part of the contract).
#include <map>
#include <string>
#include <string_view>

#include "src/contracts/records.hpp"

namespace sot::contracts::detail {

std::string line_name(int line);

// Interns runs and variable sets while records are read.
class SetBuilder {
 public:
  SetBuilder(std::string file, std::string default_tracker);
  int run(std::string_view tracker, std::string_view variant);
  int vars(VarSet v);
  TrackRecordSet& set() { return set_; }
  /// The set, or an InputError naming the file when no record was read (`what` says what the file
  /// held instead: "is empty", "has only a header", ...).
  TrackRecordSet finish(std::string_view what);

 private:
  std::string default_tracker_;
  TrackRecordSet set_;
  std::map<RunKey, int> run_index_;
  std::map<VarSet, int> var_index_;
};

// The parts of a box as read, validated into a Box.
struct BoxFields {
  double t[3] = {0, 0, 0}, s[3] = {0, 0, 0}, q[4] = {1, 0, 0, 0}, yaw = 0;
  bool has_t = false, has_s = false, has_q = false, has_yaw = false;
};
Box make_box(const BoxFields& f, const std::string& file, int line);

Token parse_token(std::string_view text, const std::string& file, int line, std::string_view field);

/// A tracker / variant name, variable name or value: at most kMaxNameBytes, no control character.
void check_name(std::string_view value, const std::string& file, int line, std::string_view field);
/// A record's tracker or variant: label_problem's rule (an empty value passes: the default tracker, no variant).
void check_label(std::string_view value, const std::string& file, int line, std::string_view field);

/// num_points_with_cues given as a number: an integer in 0..kMaxCuePoints.
int cue_points(double value, const std::string& file, int line);

std::string_view trim(std::string_view s);

}  // namespace sot::contracts::detail

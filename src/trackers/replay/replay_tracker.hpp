#pragma once
// `replay`: plays back a predictions file (the engine's records, JSON lines or CSV,
// src/contracts/README.md) as a tracker, so results computed elsewhere (a GPU model, another
// harness) go through the same runner, records and reports. It reads no points. One run of a
// multi-run file is picked with `tracker` / `variant`. The file is read once per process and
// shared by every instance (keyed by path, modification time and size, and the run).
#include <map>
#include <memory>
#include <string>
#include <utility>

#include "src/core/params.hpp"
#include "src/core/token.hpp"
#include "src/trackers/tracker.hpp"

namespace sot::trackers {

struct ReplayParams {
  std::string predictions;  ///< records file (.csv: CSV, else JSON lines)
  std::string tracker;      ///< run to play ("" = any; the file's stem names runs without a tracker field)
  std::string variant;      ///< variant of that run ("" = any, or the run without a variant)
};

const params::Schema<ReplayParams>& replay_params_schema();

/// The boxes of one run, by (tracklet, sample).
struct ReplayIndex {
  std::string file;
  std::string run;  ///< the run's label, for messages
  std::map<std::pair<Token, Token>, Box> boxes;
};

/// The run of `params` from its file (cached). Throws InputError naming the file for a file that
/// cannot be read, a malformed record, no or several matching runs, or a frame given twice.
std::shared_ptr<const ReplayIndex> load_replay_index(const ReplayParams& params);

class ReplayTracker : public Tracker {
 public:
  /// Reads the file (InputError as load_replay_index).
  explicit ReplayTracker(const ReplayParams& params);
  void init(const contracts::Frame& frame, const contracts::FirstBox& first) override;
  /// The recorded box of (tracklet, frame.sample_token); TrackerError naming the file, the run,
  /// the tracklet and the sample when the file has none.
  TrackOutput track(const contracts::Frame& frame, const Box& reference) override;

 private:
  std::shared_ptr<const ReplayIndex> index_;
  Token tracklet_;
  bool initialised_ = false;
};

}  // namespace sot::trackers

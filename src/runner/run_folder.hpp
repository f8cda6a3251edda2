#pragma once
// The output folder of a run (src/runner/README.md):
//   run.json           the config as run (normalised), the protocol fingerprint, the shard
//   parts/NNNNNN.jsonl one file per finished tracklet, written atomically and synced: a header
//                      line (the tracklet, its failures, its record count and their checksum)
//                      then its records; --resume skips tracklets whose part checks out and
//                      recomputes the others, so an interrupted run finishes with the same bytes
//   predictions.jsonl  every record (engine format), parts in tracklet order
//   failures.json      every failed tracklet x run: tracklet, category, run, frame, message
// (the app adds the engine's reports under report/).
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/core/error.hpp"

namespace sot::runner {

struct ExperimentConfig;

/// One of N disjoint parts of a run: tracklet i belongs to shard i mod N.
struct Shard {
  int index = 0, count = 1;
  /// "i/N" with 0 <= i < N <= 100000, decimal digits only. Throws InputError naming `option`.
  static Shard parse(const std::string& text, const std::string& option = "--shard");
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
  bool owns(std::size_t tracklet) const { return tracklet % static_cast<std::size_t>(count) == static_cast<std::size_t>(index); }
};

/// A tracklet x tracker run that could not finish. Its frames have no records; the report counts
/// them as overlap 0 (the engine's allow_missing) and says how many there were.
struct Failure {
  std::size_t index = 0;    ///< tracklet index in the run's tracklet set
  std::string tracklet;     ///< instance token
  std::string category;
  std::string run;          ///< "label [variant]"
  long frame = -1;          ///< tracklet frame index (-1: not known)
  std::string message;
};
nlohmann::json to_json(const Failure& f);
Failure failure_from_json(const nlohmann::json& j, const std::string& file);

/// The files the config's trackers name (weights, replayed predictions: TrackerSpec::file_params)
/// with their content hashes: {"trackers[i].params.KEY": {"file": PATH, "hash": HEX}}. A run's
/// identity is its inputs as well as its config text: the same path with new bytes is another
/// run. InputError naming a file that cannot be read.
nlohmann::json input_hashes(const ExperimentConfig& config);

/// What run.json holds: the config (without the output folder), the fingerprint lines, the
/// tracklet count, the shard and the input hashes (input_hashes).
nlohmann::json run_header(const nlohmann::json& config, const std::vector<std::string>& fingerprint, std::size_t tracklets,
                          const Shard& shard, const nlohmann::json& inputs = nlohmann::json::object());

/// Makes `dir` ready for a run with this header: a new or empty folder gets run.json; with
/// `resume`, a folder whose run.json equals the header is reused (its parts are kept). Throws
/// InputError naming the folder otherwise (not empty without --resume, a different run.json), or
/// naming the input file whose bytes changed since the run began.
/// `when_not_empty` is the advice of the not-empty error (a command without --resume says its own).
void prepare_run_folder(const std::string& dir, const nlohmann::json& header, bool resume,
                        std::string_view when_not_empty = "pass --resume to continue the run it holds, or choose another --out");
/// Reads run.json of a run folder.
nlohmann::json read_run_header(const std::string& dir);

std::string part_path(const std::string& dir, std::size_t tracklet);
bool has_part(const std::string& dir, std::size_t tracklet);
/// Writes a part (write_file_atomically: whole and synced): the header line (tracklet, index, failures, record count, checksum of the
/// record bytes), then the record lines.
void write_part(const std::string& dir, std::size_t tracklet, const std::string& token, const std::vector<Failure>& failures,
                const std::string& records);

/// A part read back and checked against its header.
struct Part {
  std::vector<Failure> failures;
  std::string records;  ///< the record lines
  long count = 0;       ///< how many
};
/// Reads tracklet `tracklet`'s part in `dir` and checks it: a header line that parses, the index
/// of its file name, and records whose count and checksum equal the header's. Throws InputError
/// naming the part file and what is wrong with it (a missing file says the tracklet did not finish).
Part read_part(const std::string& dir, std::size_t tracklet);
/// The problem read_part finds with an existing part ("" when it is sound).
std::string part_problem(const std::string& dir, std::size_t tracklet);

struct Assembled {
  std::string predictions;      ///< path of predictions.jsonl
  std::string failures_file;    ///< path of failures.json
  std::vector<Failure> failures;
  long records = 0;
};
/// Writes predictions.jsonl and failures.json of `dir` from the parts of the given tracklets
/// (ascending), read from `part_dirs[k]` for tracklet k's shard folder (`part_dir_of`).
Assembled assemble(const std::string& dir, const std::vector<std::size_t>& tracklets,
                   const std::vector<std::string>& part_dir_of);

/// Combines the folders of shards 0..N-1 of one run (the same run.json apart from the shard, the
/// output and the dataroot) into `out` (new or empty): run.json as an unsharded run's, every
/// part, predictions.jsonl and failures.json, byte for byte what one unsharded run writes.
/// Throws InputError naming the folder for a missing, repeated or unfinished shard or a
/// different run, and naming the part for one that does not check out (read_part: an
/// UnsoundShardError, to which the command adds how to finish the shard).
Assembled merge_shards(const std::vector<std::string>& dirs, const std::string& out);

/// The InputError of a shard whose part of a tracklet is missing or unsound.
class UnsoundShardError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace sot::runner

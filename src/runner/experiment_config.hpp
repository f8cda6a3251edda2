#pragma once
// An experiment: configs/experiments/NAME.json, read with the one parameter reader
// (src/core/params.hpp): unknown keys are errors naming their path ("trackers[0].params.q"),
// every value is checked, and the config as run is written back whole (normalised: every default
// spelled out), so a run folder says exactly what ran. Format in src/runner/README.md.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/contracts/eval_settings.hpp"
#include "src/cues/config.hpp"
#include "src/cues/virtual_points.hpp"
#include "src/masks/mask_source.hpp"

namespace sot::runner {

/// Where the reference (previous) box of frame t comes from (Open3DSOT's `reference_BB`).
enum class ReferenceMode {
  previous_result,  ///< the tracker's own box of frame t-1: the protocol (default)
  previous_gt,      ///< the ground-truth box of frame t-1: an upper-bound diagnostic
};
/// "previous_result" / "previous_gt" (the records' `vars` value).
std::string reference_mode_name(ReferenceMode mode);
/// Parses the names above; throws InputError naming `file` and `where`.
ReferenceMode parse_reference_mode(const std::string& text, const std::string& file, const std::string& where);

/// One tracker of the run: a registered name, its parameters (normalised by TrackerSpec::normalise)
/// and the run label its records carry (`tracker` field; default: the name).
struct TrackerRun {
  std::string name;
  std::string label;
  nlohmann::json params = nlohmann::json::object();
  /// The labels of the cue variants this tracker runs with (config key `runs_with`); empty (or
  /// absent) = every variant. (A learned tracker has one weights file for raw frames and one for
  /// frames with cues.)
  std::vector<std::string> runs_with_labels;

  bool runs_with(const std::string& variant_label) const;
};

/// One cue variant: cues off, or on with a cue configuration, a mask source and a resolution.
struct CueVariant {
  std::string label;       ///< the records' `variant` (default: "cues-off" / "cues-on")
  bool cues = false;
  masks::MaskSource masks;  ///< files | files@WxH | oracle | ..., with the resolution (0x0: the images' own, or the set's)
  std::string resolution;  ///< WIDTHxHEIGHT as given ("" = none: the masks' own size)
  cues::CueConfig config;  ///< the generator's parameters (seed: the experiment's unless given)
  cues::VirtualPoints points;  ///< generated (from `masks` with `config`), or read from MVP files (masks, resolution, config unused)
};

// The evaluation settings the run carries to the engine (src/contracts/eval_settings.hpp: the
// `breakdowns` and `report` blocks, declared and checked there).
using contracts::Breakdowns;
using contracts::ReportSettings;

enum class OnError { fail, skip };

struct ExperimentConfig {
  std::string dataroot, version = "v1.0-trainval";
  std::string split = "val";
  std::vector<std::string> scenes;       ///< explicit scene names (override split)
  std::vector<std::string> categories;   ///< tracking categories; empty or ["all"] = the seven
  std::vector<TrackerRun> trackers;
  std::vector<CueVariant> variants;      ///< default: one, cues off
  ReferenceMode reference = ReferenceMode::previous_result;
  Breakdowns breakdowns;
  ReportSettings report;
  std::string output = "runs/experiment";  ///< output folder (the command line's --out overrides it)
  std::uint64_t seed = 0;                ///< default seed of every cue variant
  OnError on_error = OnError::skip;      ///< fail: the first failing tracklet stops the run (--strict)

  bool any_points() const;  ///< some tracker reads points (else scans are not read at all)
  std::size_t run_count() const;  ///< (tracker, variant) runs: every tracker x the variants it runs with
};

/// The records' experiment variables of a tracker run x cue variant (sorted by name): tracker,
/// cues, masks, strategy, lambda, resolution, association, reference ("-" where cues are off).
std::vector<std::pair<std::string, std::string>> run_vars(const TrackerRun& tracker, const CueVariant& variant,
                                                          ReferenceMode reference);

/// Reads an experiment from a JSON document (`file` names it in errors). Tracker names must be
/// registered (trackers::registry()); labels must be unique.
ExperimentConfig read_experiment_config(const nlohmann::json& j, const std::string& file);
/// The config as run: every parameter, defaults included; reads back to the same config.
nlohmann::json to_json(const ExperimentConfig& c);

}  // namespace sot::runner

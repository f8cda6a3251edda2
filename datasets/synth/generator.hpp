#pragma once
// `sotbench generate`: writes a dataset in the exact nuScenes devkit format (tables,
// samples/LIDAR_TOP/*.pcd.bin, camera JPEGs, instance masks) from a preset, deterministically:
// the same preset and seed give byte-identical files on any thread count.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "datasets/synth/box_fit.hpp"
#include "datasets/synth/config.hpp"
#include "datasets/synth/realism.hpp"
#include "datasets/nuscenes/dataset.hpp"
#include "src/contracts/dataset.hpp"

namespace sot::synth {

/// A section the caller adds to the report: its JSON key and value in generation_report.json, and
/// its text (Markdown: a title line and a table), printed and written to generation_report.md.
struct ReportSection {
  std::string key;
  nlohmann::json json;
  std::string text;
};

struct GenerationOptions {
  std::string dataroot;        ///< output folder (the dataset's dataroot)
  std::uint64_t seed = 0;
  int threads = 0;             ///< scenes generated in parallel; 0 = all hardware threads
  std::optional<bool> images;  ///< overrides the preset's output.images (--no-images)
  /// Computed from the written dataset (opened from its tables) and its val-split tracklets, added to
  /// the report and the printed summary. `sotbench generate` adds the difficulty floors and the
  /// fidelity table with it: they need the evaluation engine and the cue generator, which this
  /// library must not use (data-flow order).
  std::function<std::vector<ReportSection>(const nuscenes::Dataset&, const contracts::TrackletSet&)> extra_report;
};

struct RecordCounts {
  std::size_t log = 0, scene = 0, sample = 0, sample_data = 0, ego_pose = 0, calibrated_sensor = 0, sensor = 0,
              instance = 0, sample_annotation = 0, category = 0;
};

struct GenerationResult {
  std::string dataroot, version, preset;
  std::uint64_t seed = 0;
  RecordCounts records;
  ScanStatistics scan;
  AnnotationStatistics annotations;
  ScalingSensitivity box_scaling;  ///< points in the annotation boxes at scale 1, 0.999, 1.001 (not for table-only presets)
  StageTimes times;
  /// The mask sets written, in output.segmentor_sizes order: the size ("800x450"), its folder
  /// ("masks" for the cameras' own size, "masks@800x450") and what it holds and cost.
  struct MaskSet {
    std::string size, folder;
    MaskSetStatistics stats;
  };
  std::vector<MaskSet> mask_sets;
  double wall_seconds = 0.0;
  int threads = 0;
  std::string fingerprint_text;     ///< protocol fingerprint (val split) of the generated tables
  nlohmann::json fingerprint_json;  ///< per category: tracklets, frames
  std::vector<ReportSection> extra;  ///< from GenerationOptions::extra_report

  /// generation_report.md: the caller's sections (difficulty floors, fidelity) as Markdown.
  std::string to_markdown() const;

  nlohmann::json to_json() const;
  std::string to_text() const;
};

/// Generates the dataset and writes `<dataroot>/<version>/*.json`, the data files and
/// `<dataroot>/generation_report.json`. Throws InputError on a bad config or an unwritable output.
GenerationResult generate_dataset(const GeneratorConfig& config, const GenerationOptions& options);

}  // namespace sot::synth

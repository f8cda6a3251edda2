#pragma once
// How close a generated dataset is to the statistics nuScenes publishes (the fidelity table of
// every generation report, datasets/synth/README.md "Calibration"): per Table I category the
// tracklet frames per 150 scenes against the real val counts of the paper's Table I header, and
// Fig. 1's shares of car annotations by LiDAR points, raw and with the default virtual cues.
// Each statistic carries the band the generator's presets are calibrated to.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "datasets/nuscenes/dataset.hpp"
#include "src/contracts/dataset.hpp"

namespace sot::app {

struct FidelityRow {
  std::string statistic;  ///< e.g. "Car frames per 150 scenes"
  double generated = 0, published = 0;
  /// Of `generated`, over scenes (scenes are the sampling unit: each has its own world): the spread
  /// a dataset of as many scenes with another seed would show. 0 = not measured.
  double standard_error = 0;
  double low = 0, high = 0;  ///< the band the presets are calibrated to
  bool percent = false;      ///< a share (printed in %) rather than a count
  std::string source;        ///< where the published number is from
  bool within() const { return generated >= low && generated <= high; }
};

struct Fidelity {
  std::string split;        ///< the split measured (the preset's scene names: val, or train_track)
  std::size_t scenes = 0;   ///< its scenes in the dataset
  std::vector<FidelityRow> rows;
  nlohmann::json to_json() const;
  std::string to_markdown() const;  ///< a title line and a Markdown table
};

struct FidelityInputs {
  std::string split = "val";  ///< the split whose scenes are measured
  bool scans = true;          ///< the dataset has LiDAR files (Fig. 1's raw shares)
  bool masks = true;          ///< it has mask files (Fig. 1's share with cues)
  int threads = 0;
};

/// The fidelity of an open dataset. `val` is its val-split tracklet set (reused when the split is
/// val). The published numbers are the embedded paper tables' (eval/paper_reference.hpp).
Fidelity measure_fidelity(const nuscenes::Dataset& dataset, const contracts::TrackletSet& val, const FidelityInputs& inputs);

}  // namespace sot::app

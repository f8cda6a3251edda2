#include "src/app/fidelity.hpp"

#include <cstdio>
#include <sstream>

#include "eval/paper_reference.hpp"
#include "src/app/cue_pass.hpp"
#include "src/app/dataset_options.hpp"
#include "src/contracts/protocol.hpp"
#include "src/cues/point_stats.hpp"

namespace sot::app {

namespace {

// The bands the presets are calibrated to: frame counts within 10% of the real val counts, and
// Fig. 1's shares within 3 (raw < 50), 2 (raw > 300) and 5 (with cues < 50) percentage points. The
// cue share is the widest: it also depends on the simulated segmentor and the cue settings.
constexpr double kFramesTolerance = 0.10;
constexpr double kRawBelow50Points = 0.03, kRawAbove300Points = 0.02, kCuesBelow50Points = 0.05;
// The paper's Table I counts the 150 scenes of the official val split.
constexpr double kValScenes = 150.0;

std::string number_text(double v, bool percent) {
  char buf[64];
  if (percent)
    std::snprintf(buf, sizeof buf, "%.1f%%", 100.0 * v);
  else
    std::snprintf(buf, sizeof buf, "%.0f", v);
  return buf;
}

}  // namespace

Fidelity measure_fidelity(const nuscenes::Dataset& dataset, const contracts::TrackletSet& val, const FidelityInputs& inputs) {
  Fidelity f;
  f.split = inputs.split;
  DatasetOptions selection;
  selection.split = inputs.split;
  std::vector<std::string> scenes;  // the split's scenes the dataset has (the official list names all of them)
  for (const std::string& name : selected_scenes(selection, dataset))
    if (dataset.scene_by_name(name) != nuscenes::kNone) scenes.push_back(name);
  f.scenes = scenes.size();
  if (f.scenes == 0) return f;
  const contracts::TrackletSet own = inputs.split == "val" ? contracts::TrackletSet{} : dataset.tracklets({inputs.split, {}, {}});
  const contracts::TrackletSet& set = inputs.split == "val" ? val : own;
  const eval::PaperTables& paper = eval::paper_tables();
  const double scale = kValScenes / static_cast<double>(f.scenes);
  double total = 0;
  for (const std::string& category : contracts::protocol_names().table1_categories) {
    const auto it = set.fingerprint.per_category.find(category);
    const double frames = it == set.fingerprint.per_category.end() ? 0.0 : static_cast<double>(it->second.frames) * scale;
    const double published = static_cast<double>(paper.table1_frames.at(category));
    total += frames;
    f.rows.push_back({category + " frames per 150 scenes", frames, published, published * (1 - kFramesTolerance),
                      published * (1 + kFramesTolerance), false, "paper Table I header (real val frames)"});
  }
  const double published_total = static_cast<double>(paper.table1_frames.at("Mean"));
  f.rows.push_back({"Table I's five, frames per 150 scenes", total, published_total, published_total * (1 - kFramesTolerance),
                    published_total * (1 + kFramesTolerance), false, "paper Table I header (real val frames)"});
  if (!inputs.scans) return f;

  // Fig. 1 counts every car annotation of the split's keyframes, its points recounted from the scan
  // with the devkit's rule, as `sotbench stats` does (the same pass).
  const std::vector<contracts::Keyframe> keyframes = dataset.keyframes(scenes);
  std::optional<cues::CueConfig> config;
  if (inputs.masks) config = cues::CueConfig{};
  const CuePassResult pass = run_cue_pass(dataset, keyframes, config, masks::MaskSource{}, cues::VirtualPoints{}, inputs.threads, "");
  const auto histograms = cues::histograms_by_category(keyframes, pass.box_points);
  const auto car = histograms.find("Car");
  const cues::PointHistogram h = car == histograms.end() ? cues::PointHistogram{} : car->second;
  const double n = static_cast<double>(std::max<std::size_t>(1, h.annotations));
  const eval::PaperFigure1& fig1 = paper.figure1;
  f.rows.push_back({"car annotations with < 50 LiDAR points", static_cast<double>(h.raw[0]) / n, fig1.raw_below_50,
                    fig1.raw_below_50 - kRawBelow50Points, fig1.raw_below_50 + kRawBelow50Points, true, "paper Fig. 1"});
  f.rows.push_back({"car annotations with > 300 LiDAR points", static_cast<double>(h.raw[2]) / n, fig1.raw_above_300,
                    fig1.raw_above_300 - kRawAbove300Points, fig1.raw_above_300 + kRawAbove300Points, true, "paper Fig. 1"});
  if (inputs.masks)
    f.rows.push_back({"car annotations with < 50 points, raw + default cues", static_cast<double>(h.with_cues[0]) / n,
                      fig1.cues_below_50, fig1.cues_below_50 - kCuesBelow50Points, fig1.cues_below_50 + kCuesBelow50Points, true,
                      "paper Fig. 1"});
  return f;
}

nlohmann::json Fidelity::to_json() const {
  nlohmann::json j;
  j["split"] = split;
  j["scenes"] = scenes;
  j["statistics"] = nlohmann::json::array();
  for (const FidelityRow& r : rows)
    j["statistics"].push_back({{"statistic", r.statistic}, {"generated", r.generated}, {"published", r.published},
                               {"band", {r.low, r.high}}, {"within_band", r.within()}, {"source", r.source}});
  return j;
}

std::string Fidelity::to_markdown() const {
  std::ostringstream o;
  o << "## Fidelity: generated against published (" << split << " split, " << scenes << " scenes; datasets/synth/README.md, "
    << "\"Calibration\")\n\n";
  if (rows.empty()) {
    o << "The dataset has no " << split << " scenes.\n";
    return o.str();
  }
  o << "| statistic | generated | published | band | within | source |\n|---|---:|---:|---|---|---|\n";
  for (const FidelityRow& r : rows)
    o << "| " << r.statistic << " | " << number_text(r.generated, r.percent) << " | " << number_text(r.published, r.percent) << " | "
      << number_text(r.low, r.percent) << " - " << number_text(r.high, r.percent) << " | " << (r.within() ? "yes" : "**no**") << " | "
      << r.source << " |\n";
  return o.str();
}

}  // namespace sot::app

#include "src/app/fidelity.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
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

// Standard error of sum(y) * scale over n independent scenes.
double sum_standard_error(const std::vector<double>& y, double scale) {
  const double n = static_cast<double>(y.size());
  if (y.size() < 2) return 0.0;
  double mean = 0, ss = 0;
  for (double v : y) mean += v / n;
  for (double v : y) ss += (v - mean) * (v - mean);
  return scale * std::sqrt(n * ss / (n - 1));
}

// Standard error of the ratio sum(y) / sum(x) over scenes (the linearised cluster estimate).
double ratio_standard_error(const std::vector<double>& y, const std::vector<double>& x) {
  const double n = static_cast<double>(y.size());
  double sy = 0, sx = 0;
  for (std::size_t i = 0; i < y.size(); ++i) sy += y[i], sx += x[i];
  if (y.size() < 2 || sx <= 0) return 0.0;
  const double r = sy / sx;
  double ss = 0;
  for (std::size_t i = 0; i < y.size(); ++i) ss += (y[i] - r * x[i]) * (y[i] - r * x[i]);
  return std::sqrt(n / (n - 1) * ss) / sx;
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
  std::map<std::string, std::size_t> scene_index;
  for (std::size_t i = 0; i < scenes.size(); ++i) scene_index[scenes[i]] = i;
  const std::vector<std::string>& categories = contracts::protocol_names().table1_categories;
  std::map<std::string, std::vector<double>> per_scene;  // category ("" = the five) -> frames per scene
  for (const std::string& c : categories) per_scene[c].assign(scenes.size(), 0.0);
  per_scene[""].assign(scenes.size(), 0.0);
  for (const contracts::Tracklet& t : set.tracklets) {
    const auto c = per_scene.find(t.category);
    const auto s = scene_index.find(t.scene_name);
    if (c == per_scene.end() || t.category.empty() || s == scene_index.end()) continue;
    c->second[s->second] += static_cast<double>(t.frames.size());
    per_scene[""][s->second] += static_cast<double>(t.frames.size());
  }
  const auto frames_row = [&](const std::string& name, const std::string& key, double published) {
    double sum = 0;
    for (double v : per_scene[key]) sum += v;
    f.rows.push_back({name + " frames per 150 scenes", sum * scale, published, sum_standard_error(per_scene[key], scale),
                      published * (1 - kFramesTolerance), published * (1 + kFramesTolerance), false,
                      "paper Table I header (real val frames)"});
  };
  for (const std::string& category : categories) frames_row(category, category, static_cast<double>(paper.table1_frames.at(category)));
  frames_row("Table I's five", "", static_cast<double>(paper.table1_frames.at("Mean")));
  if (!inputs.scans) return f;

  // Fig. 1 counts every car annotation of the split's keyframes, its points recounted from the scan
  // with the devkit's rule, as `sotbench stats` does (the same pass).
  std::vector<contracts::Keyframe> keyframes;
  std::vector<std::size_t> keyframe_scene;
  for (std::size_t i = 0; i < scenes.size(); ++i)
    for (contracts::Keyframe& k : dataset.keyframes({scenes[i]})) {
      keyframes.push_back(std::move(k));
      keyframe_scene.push_back(i);
    }
  std::optional<cues::CueConfig> config;
  if (inputs.masks) config = cues::CueConfig{};
  const CuePassResult pass = run_cue_pass(dataset, keyframes, config, masks::MaskSource{}, cues::VirtualPoints{}, inputs.threads, "");
  // Per scene: car annotations, and those below 50 / above 300 raw points, below 50 with cues.
  std::vector<double> cars(scenes.size(), 0.0), below(scenes.size(), 0.0), above(scenes.size(), 0.0), below_cues(scenes.size(), 0.0);
  for (std::size_t i = 0; i < keyframes.size(); ++i)
    for (std::size_t b = 0; b < keyframes[i].boxes.size(); ++b) {
      if (cues::category_of(keyframes[i].boxes[b]) != "Car") continue;
      const cues::BoxPoints& p = pass.box_points[i][b];
      const std::size_t s = keyframe_scene[i];
      cars[s] += 1;
      below[s] += cues::coarse_bin(p.raw) == 0;  // Fig. 1's bins: < 50, 50-300, > 300
      above[s] += cues::coarse_bin(p.raw) == 2;
      below_cues[s] += cues::coarse_bin(p.with_cues) == 0;
    }
  double n = 0, nb = 0, na = 0, nc = 0;
  for (std::size_t s = 0; s < scenes.size(); ++s) n += cars[s], nb += below[s], na += above[s], nc += below_cues[s];
  n = std::max(1.0, n);
  const eval::PaperFigure1& fig1 = paper.figure1;
  f.rows.push_back({"car annotations with < 50 LiDAR points", nb / n, fig1.raw_below_50, ratio_standard_error(below, cars),
                    fig1.raw_below_50 - kRawBelow50Points, fig1.raw_below_50 + kRawBelow50Points, true, "paper Fig. 1"});
  f.rows.push_back({"car annotations with > 300 LiDAR points", na / n, fig1.raw_above_300, ratio_standard_error(above, cars),
                    fig1.raw_above_300 - kRawAbove300Points, fig1.raw_above_300 + kRawAbove300Points, true, "paper Fig. 1"});
  if (inputs.masks)
    f.rows.push_back({"car annotations with < 50 points, raw + default cues", nc / n, fig1.cues_below_50,
                      ratio_standard_error(below_cues, cars), fig1.cues_below_50 - kCuesBelow50Points,
                      fig1.cues_below_50 + kCuesBelow50Points, true, "paper Fig. 1"});
  return f;
}

nlohmann::json Fidelity::to_json() const {
  nlohmann::json j;
  j["split"] = split;
  j["scenes"] = scenes;
  j["statistics"] = nlohmann::json::array();
  for (const FidelityRow& r : rows)
    j["statistics"].push_back({{"statistic", r.statistic}, {"generated", r.generated}, {"standard_error", r.standard_error}, {"published", r.published},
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
  o << "| statistic | generated (SE over scenes) | published | band | within | source |\n|---|---:|---:|---|---|---|\n";
  for (const FidelityRow& r : rows)
    o << "| " << r.statistic << " | " << number_text(r.generated, r.percent) << " (" << number_text(r.standard_error, r.percent) << ") | " << number_text(r.published, r.percent) << " | "
      << number_text(r.low, r.percent) << " - " << number_text(r.high, r.percent) << " | " << (r.within() ? "yes" : "**no**") << " | "
      << r.source << " |\n";
  return o.str();
}

}  // namespace sot::app

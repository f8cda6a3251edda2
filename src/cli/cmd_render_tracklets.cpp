// `sotbench render-tracklets`: a bird's-eye picture of a few tracklets of a run folder (the
// paper's Fig. 3): per tracklet a row of panels over its frames with the raw points, the virtual
// cues of the cue-on variant (regenerated through the runner's own add_cues), the GT box
// and the boxes of the chosen runs; tracklets named or picked where the runs differ most
// (eval/tracklet_pick.hpp). The per-tracklet Success comes from the OPE engine on the run's
// predictions, so it is the number of the run's report (tracklets.csv).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <tuple>

#include "eval/evaluate.hpp"
#include "eval/tracklet_adapter.hpp"
#include "eval/tracklet_pick.hpp"
#include "eval/tracklet_picture.hpp"
#include "src/cli/cli_options.hpp"
#include "src/cli/command.hpp"
#include "src/app/dataset_options.hpp"
#include "src/app/options.hpp"
#include "src/app/run_evaluation.hpp"
#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/params.hpp"
#include "src/runner/steps.hpp"
#include "src/runner/run_experiment.hpp"
#include "src/runner/run_folder.hpp"
#include "src/trackers/registry.hpp"

namespace {

namespace fs = std::filesystem;
using sot::InputError;
using sot::quote_for_error;

constexpr int kMaxFrames = 12, kMaxPick = 50;

struct RenderTrackletsOptions {
  std::string run_dir, dataroot, version, out;
  std::vector<std::string> runs, tracklets;
  int pick = 0, frames = 5, threads = 0;
  bool out_given = false;  ///< --out was on the command line (then "" is an error, not the default)
};

// Everything given on the command line that can be checked before loading the data.
void check_options(const RenderTrackletsOptions& o, const std::string& out) {
  if (!o.tracklets.empty() && o.pick > 0) throw InputError("", "--pick", "give either --tracklet or --pick, not both");
  sot::app::check_output_file("--out", o.out_given ? o.out : out, {{"the dataset", o.dataroot}}, {sot::app::OutputKind::png, ""});
  if (out.size() < 5 || out.substr(out.size() - 4) != ".png") throw InputError(out, "--out", "the picture must be a .png file");
  const fs::path parent = fs::path(out).parent_path();
  if (!parent.empty() && !fs::is_directory(parent)) throw InputError(out, "--out", "cannot write the picture: no folder " + parent.string());
}

struct RunChoice {
  std::vector<int> runs;  ///< indices into EvalResult::runs, in the picture's order
};


const sot::runner::CueVariant* variant_named(const sot::runner::ExperimentConfig& c, const std::string& label) {
  for (const auto& v : c.variants)
    if (v.label == label) return &v;
  return nullptr;
}

// --runs LABEL/VARIANT ..., or the defaults: p2p-lite without and with cues; else the first
// tracker that reads points with a cues-off and a cues-on variant; else the first two runs.
std::vector<int> choose_runs(const std::vector<std::string>& given, const sot::eval::EvalResult& result,
                             const sot::runner::ExperimentConfig& config, const std::string& run_json) {
  const auto find = [&](const std::string& tracker, const std::string& variant) {
    for (std::size_t r = 0; r < result.runs.size(); ++r)
      if (result.runs[r].key.tracker == tracker && result.runs[r].key.variant == variant) return static_cast<int>(r);
    return -1;
  };
  std::vector<int> out;
  if (!given.empty()) {
    std::string known;
    for (const auto& r : result.runs) known += (known.empty() ? "" : ", ") + r.key.slash_label();
    for (const std::string& g : given) {
      const auto slash = g.find('/');
      if (slash == std::string::npos)
        throw InputError("", "--runs", quote_for_error(g) + " is not LABEL/VARIANT (runs of " + run_json + ": " + known + ")");
      const int r = find(g.substr(0, slash), g.substr(slash + 1));
      if (r < 0) throw InputError(run_json, "--runs", "unknown run " + quote_for_error(g) + " (runs: " + known + ")");
      if (std::find(out.begin(), out.end(), r) != out.end()) throw InputError("", "--runs", "run " + quote_for_error(g) + " given twice");
      out.push_back(r);
    }
    return out;
  }
  std::string off, on;  // the first cues-off and the first cues-on variant
  for (const auto& v : config.variants) {
    std::string& first = v.cues ? on : off;
    if (first.empty()) first = v.label;
  }
  const auto pair_of = [&](const sot::runner::TrackerRun& t) {
    const int a = off.empty() ? -1 : find(t.label, off), b = on.empty() ? -1 : find(t.label, on);
    return a >= 0 && b >= 0 ? std::vector<int>{a, b} : std::vector<int>{};
  };
  for (const auto& t : config.trackers)
    if (t.name == "p2p-lite")
      if (auto p = pair_of(t); !p.empty()) return p;
  for (const auto& t : config.trackers)
    if (const auto* spec = sot::trackers::registry().find(t.name); spec != nullptr && spec->uses_points)
      if (auto p = pair_of(t); !p.empty()) return p;
  for (std::size_t r = 0; r < result.runs.size() && r < 2; ++r) out.push_back(static_cast<int>(r));
  return out;
}

// --tracklet TOKEN: a full token or a unique prefix of one of the run's tracklets.
std::size_t find_tracklet(const sot::contracts::TrackletSet& set, const std::string& given, const std::string& run_json) {
  if (given.empty() || given.size() > 32 || given.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos)
    throw InputError("", "--tracklet", quote_for_error(given) + " is not a token (1 to 32 hex digits)");
  std::string lower = given;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  std::vector<std::size_t> hits;
  for (std::size_t t = 0; t < set.tracklets.size(); ++t)
    if (set.tracklets[t].instance_token.str().compare(0, lower.size(), lower) == 0) hits.push_back(t);
  if (hits.empty()) throw InputError(run_json, "--tracklet " + lower, "not a tracklet of this run (" + std::to_string(set.tracklets.size()) + " tracklets)");
  if (hits.size() > 1)
    throw InputError(run_json, "--tracklet " + lower, "matches " + std::to_string(hits.size()) + " tracklets (give more digits)");
  return hits[0];
}

struct RunData {
  sot::runner::ExperimentConfig config;
  sot::app::LoadedTracklets loaded;
  sot::contracts::TrackRecordSet records;
  sot::eval::EvalResult result;
};

RunData load_run(const RenderTrackletsOptions& o) {
  const std::string run_json = (fs::path(o.run_dir) / "run.json").string();
  const nlohmann::json header = sot::runner::read_run_header(o.run_dir);
  if (header["shard"] != "0/1")
    throw InputError(run_json, "shard", "is shard " + header["shard"].get<std::string>() + " of a run: merge the shards first (sotbench merge)");
  sot::runner::ExperimentConfig config = sot::runner::read_experiment_config(header["config"], run_json);
  if (!o.dataroot.empty()) config.dataroot = o.dataroot;
  if (!o.version.empty()) config.version = o.version;
  const std::string predictions = (fs::path(o.run_dir) / "predictions.jsonl").string();
  const std::string failures = (fs::path(o.run_dir) / "failures.json").string();
  for (const std::string* f : {&predictions, &failures})
    if (!fs::exists(*f)) throw InputError(*f, "", "missing: the run is not finished (sotbench run --resume)");
  const nlohmann::json failed = sot::params::load(failures);
  const std::size_t n_failed = sot::params::Value(failed, failures).get<std::size_t>("failed");

  sot::app::LoadedTracklets loaded = sot::app::load_tracklets(sot::app::dataset_options_of(config, o.threads, run_json));
  if (sot::app::fingerprint_lines_of(loaded.set) != header["fingerprint"].get<std::vector<std::string>>())
    throw InputError(run_json, "fingerprint", "differs from the data at " + config.dataroot + " (another dataset or version)");
  sot::contracts::TrackRecordSet records = sot::contracts::read_records(predictions, "run");
  const sot::eval::GroundTruth gt = sot::eval::ground_truth_from(loaded.set, loaded.categories, {});
  const sot::eval::GroundTruthIndex index(gt);
  sot::eval::EvalConfig ec;
  ec.allow_missing = n_failed > 0;  // as the run's own report: a failed tracklet x run scores 0
  ec.threads = o.threads;
  sot::eval::EvalResult result = sot::eval::evaluate(index, {records}, ec);
  return {std::move(config), std::move(loaded), std::move(records), std::move(result)};
}

// Per tracklet and picture run: the engine's per-tracklet Success (NaN: the run has no record of
// the tracklet's category, its report shows "-").
std::vector<std::vector<double>> tracklet_success(const RunData& d, const std::vector<int>& runs) {
  std::map<std::pair<int, std::string>, double> by_run_token;
  for (const auto& row : d.result.tracklets.rows) {
    sot::eval::OpeCounts sum;
    for (const auto& c : row.cells) sum += c;
    if (const auto s = sot::eval::finalize(sum)) by_run_token[{row.run, row.bucket}] = s->success;
  }
  std::vector<std::vector<double>> out(d.loaded.set.tracklets.size());
  for (std::size_t t = 0; t < out.size(); ++t)
    for (const int r : runs) {
      const auto it = by_run_token.find({r, d.loaded.set.tracklets[t].instance_token.str()});
      out[t].push_back(it == by_run_token.end() ? std::numeric_limits<double>::quiet_NaN() : it->second);
    }
  return out;
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

void run(const RenderTrackletsOptions& o) {
  sot::trackers::register_builtin_trackers();
  (void)sot::runner::read_run_header(o.run_dir);  // a missing or garbled run folder first: it names the default --out
  const std::string out = o.out_given ? o.out : (fs::path(o.run_dir) / "tracklets.png").string();
  check_options(o, out);
  const std::string run_json = (fs::path(o.run_dir) / "run.json").string();
  const RunData d = load_run(o);
  const auto& set = d.loaded.set;
  const std::vector<int> runs = choose_runs(o.runs, d.result, d.config, run_json);
  if (runs.empty()) throw InputError((fs::path(o.run_dir) / "predictions.jsonl").string(), "", "no runs to draw");
  const auto success = tracklet_success(d, runs);

  std::vector<std::size_t> chosen;
  if (!o.tracklets.empty()) {
    for (const std::string& t : o.tracklets) chosen.push_back(find_tracklet(set, t, run_json));
  } else {
    std::vector<sot::eval::PickCandidate> candidates;
    for (std::size_t t = 0; t < set.tracklets.size(); ++t) {
      double points = 0;
      for (const auto& f : set.tracklets[t].frames) points += f.num_lidar_pts;
      candidates.push_back({set.tracklets[t].instance_token.str(), points / static_cast<double>(set.tracklets[t].frames.size()), success[t]});
    }
    chosen = sot::eval::pick_tracklets(candidates, static_cast<std::size_t>(o.pick > 0 ? o.pick : 3));
  }

  // The cues drawn: the first picture run whose variant has cues on, else the config's first.
  const sot::runner::CueVariant* cue_variant = nullptr;
  for (const int r : runs)
    if (const auto* v = variant_named(d.config, d.result.runs[static_cast<std::size_t>(r)].key.variant); v && v->cues && !cue_variant) cue_variant = v;
  for (const auto& v : d.config.variants)
    if (v.cues && !cue_variant) cue_variant = &v;

  // The records' boxes of the chosen tracklets by (run, tracklet, sample).
  std::set<sot::Token> chosen_tokens;
  for (const std::size_t t : chosen) chosen_tokens.insert(set.tracklets[t].instance_token);
  std::map<std::tuple<int, sot::Token, sot::Token>, sot::Box> boxes;
  std::vector<int> run_of_key(d.records.runs.size(), -1);
  for (std::size_t k = 0; k < d.records.runs.size(); ++k)
    for (std::size_t r = 0; r < d.result.runs.size(); ++r)
      if (d.result.runs[r].key == d.records.runs[k]) run_of_key[k] = static_cast<int>(r);
  for (const auto& rec : d.records.records)
    if (run_of_key[static_cast<std::size_t>(rec.run)] >= 0 && chosen_tokens.count(rec.tracklet) > 0) boxes[{run_of_key[static_cast<std::size_t>(rec.run)], rec.tracklet, rec.sample}] = rec.box;

  sot::eval::TrackletPicture picture;
  picture.panels_per_row = o.frames;
  for (const int r : runs) picture.runs.push_back(d.result.runs[static_cast<std::size_t>(r)].key.label());
  if (cue_variant) picture.cue_label = "virtual cues (" + cue_variant->label + ")";
  std::vector<std::vector<sot::contracts::Frame>> frames_of_row;
  frames_of_row.reserve(chosen.size());
  for (const std::size_t t : chosen) {
    const auto& tracklet = set.tracklets[t];
    const int n = static_cast<int>(tracklet.frames.size());
    // Every frame, raw and with cues, for the row's mean points in the GT box; the shown ones kept.
    const std::vector<int> shown = sot::eval::spread_frames(n, o.frames);
    std::vector<sot::contracts::Frame>& kept = frames_of_row.emplace_back();
    sot::eval::TrackletRow row;
    row.frames = n;
    double raw_sum = 0, all_sum = 0;
    for (int i = 0; i < n; ++i) {
      const auto& tf = tracklet.frames[static_cast<std::size_t>(i)];
      sot::contracts::Frame f = d.loaded.dataset.frame(tf.keyframe, true);
      const int raw = sot::count_points_in_box(tf.gt_box, f.points.xyz);
      if (cue_variant)
        f = sot::runner::add_cues(std::move(f), {&d.loaded.dataset, tf.keyframe}, *cue_variant);
      const int all = sot::count_points_in_box(tf.gt_box, f.points.xyz);
      raw_sum += raw;
      all_sum += all;
      if (std::find(shown.begin(), shown.end(), i) == shown.end()) continue;
      sot::eval::TrackletPanel panel;
      panel.frame = i;
      panel.gt = tf.gt_box;
      panel.raw_in_gt = raw;
      panel.cues_in_gt = all - raw;
      for (const int r : runs) {
        const auto it = boxes.find({r, tracklet.instance_token, tf.sample_token});
        panel.runs.push_back(i == 0 ? std::optional<sot::Box>(tf.gt_box)  // the first box is given (protocol)
                                    : it == boxes.end() ? std::nullopt : std::optional<sot::Box>(it->second));
      }
      kept.push_back(std::move(f));
      row.panels.push_back(std::move(panel));
    }
    const double l = std::max(tracklet.frames[0].gt_box.length(), tracklet.frames[0].gt_box.width());
    row.half_extent_m = std::clamp(1.2 * l + 2.0, 3.0, 40.0);
    row.title = tracklet.category + " " + tracklet.instance_token.str().substr(0, 8) + " (" + tracklet.scene_name + ", " +
                std::to_string(n) + " frames): points in the GT box, mean per frame: raw " + fixed(raw_sum / n, 1) +
                (cue_variant ? " / with cues " + fixed(all_sum / n, 1) : "");
    for (std::size_t k = 0; k < runs.size(); ++k) row.run_text.push_back(picture.runs[k] + ": Success " + (std::isfinite(success[t][k]) ? fixed(success[t][k], 2) : "-"));
    picture.rows.push_back(std::move(row));
  }
  // Point the panels at their frames now that no vector grows any more.
  for (std::size_t r = 0; r < picture.rows.size(); ++r)
    for (std::size_t p = 0; p < picture.rows[r].panels.size(); ++p) picture.rows[r].panels[p].points = &frames_of_row[r][p];

  sot::write_file_atomically(out, sot::eval::render_tracklet_picture(picture));
  const auto [w, h] = sot::eval::picture_size(picture);
  std::cout << "wrote " << out << " (" << w << " x " << h << " px): " << picture.rows.size() << " tracklet(s), runs";
  for (const auto& label : picture.runs) std::cout << " '" << label << "'";
  std::cout << (cue_variant ? ", cues of variant '" + cue_variant->label + "'" : ", no cue variant") << "\n";
  for (const auto& row : picture.rows) {
    std::cout << "  " << row.title;
    for (const auto& text : row.run_text) std::cout << "; " << text;
    std::cout << "\n";
  }
}

const sot::cli::Command kRenderTracklets{
    "render-tracklets", "Draw a bird's-eye picture of tracklets of a run folder: points, cues, GT and the runs' boxes (paper Fig. 3)",
    [](CLI::App& sub) {
      auto o = std::make_shared<RenderTrackletsOptions>();
      sub.add_option("--run", o->run_dir, "run folder of `sotbench run` (run.json, predictions.jsonl)")->required();
      sot::cli::add_dataset_override_options(sub, o->dataroot, o->version, "the run's run.json");
      sub.add_option("--runs", o->runs,
                     "runs to draw as TRACKER_LABEL/VARIANT, each in its own colour (default: p2p-lite without and with cues; else the "
                     "first tracker that reads points, without and with cues; else the first two runs)");
      sub.add_option("--tracklet", o->tracklets, "tracklets to draw: instance tokens or unique prefixes (one row each)");
      sub.add_option("--pick", o->pick,
                     "draw N tracklets picked where the runs differ most (default 3): sparse tracklets (mean GT-box points < 50) "
                     "whose per-tracklet Success differs by >= 1 between the first two runs first, then the others that differ, "
                     "then the rest; each group by the largest Success gap, ties by token (one run: the lowest Success first)")
          ->check(CLI::Range(1, kMaxPick));
      sub.add_option("--frames", o->frames, "panels per tracklet: frames spread evenly from the first to the last")
          ->capture_default_str()
          ->check(CLI::Range(1, kMaxFrames));
      CLI::Option* out = sub.add_option("--out", o->out, "the picture (.png; default RUN/tracklets.png), written atomically");
      sot::cli::add_threads_option(sub, o->threads, "threads of the evaluation; results do not depend on it");
      sub.callback([o, out] {
        o->out_given = out->count() > 0;
        run(*o);
      });
    }};

}  // namespace

sot::cli::Command sot::cli::cmd_render_tracklets() { return kRenderTracklets; }

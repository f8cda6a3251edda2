#include "src/runner/experiment_config.hpp"

#include "src/contracts/protocol.hpp"

#include <algorithm>
#include <set>

#include "src/contracts/records.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/params.hpp"
#include "src/trackers/registry.hpp"

namespace sot::runner {

namespace {

using params::Check;
using params::Range;
using params::Value;

// The plain fields of a config, declared once (the lists of trackers and variants are read below).
struct Plain {
  std::string dataroot, version = "v1.0-trainval", split = "val";
  std::vector<std::string> scenes, categories;
  std::string reference = "previous_result", output = "runs/experiment", on_error = "skip";
  std::uint64_t seed = 0;
  Breakdowns breakdowns;
};

struct DatasetBlock {
  std::string dataroot, version = "v1.0-trainval";
};

const params::Schema<DatasetBlock>& dataset_schema() {
  static const params::Schema<DatasetBlock> s = [] {
    params::Schema<DatasetBlock> b;
    b.field("dataroot", &DatasetBlock::dataroot, "", "nuScenes dataroot (relative: to the working folder); --dataroot overrides")
        .field("version", &DatasetBlock::version, "", "version folder, e.g. v1.0-trainval; --version overrides", Check::non_empty());
    return b;
  }();
  return s;
}

// The report block: plain fields, then paper_names {"tracker/variant" or "tracker": "paper row"},
// each key naming a run of this config.
ReportSettings read_report(const Value& v, const std::vector<TrackerRun>& trackers, const std::vector<CueVariant>& variants) {
  v.expect_object();
  std::vector<std::string> known = contracts::report_settings_schema().keys();
  known.push_back("paper_names");
  v.allow_only(known);
  nlohmann::json plain = v.json();
  plain.erase("paper_names");
  ReportSettings r = contracts::report_settings_schema().read(Value(plain, v.file(), v.path()));
  const auto names = v.find("paper_names");
  if (!names) return r;
  names->expect_object();
  std::vector<std::string> runs;
  for (const TrackerRun& t : trackers) {
    runs.push_back(t.label);
    for (const CueVariant& c : variants)
      if (t.runs_with(c.label)) runs.push_back(contracts::RunKey{t.label, c.label}.slash_label());
  }
  for (const auto& [key, row] : names->members()) {
    if (key == "about" || key == "comment") continue;
    if (std::find(runs.begin(), runs.end(), key) == runs.end()) {
      std::string list;
      for (const auto& k : runs) list += (list.empty() ? "" : ", ") + k;
      names->fail_at(key, "names no run of this config (tracker label or tracker/variant labels: " + list + ")");
    }
    r.paper_names[key] = row.as<std::string>(Check::non_empty());
  }
  return r;
}

const params::Schema<Plain>& plain_schema() {
  static const params::Schema<Plain> s = [] {
    params::Schema<Plain> p;
    p.field("split", &Plain::split, "", "official split (val, mini_val, ...) or 'all'", Check::non_empty())
        .field("scenes", &Plain::scenes, "", "explicit scene names (override split)")
        .field("categories", &Plain::categories, "", "tracking categories (empty or [\"all\"]: the seven)")
        .field("reference", &Plain::reference, "", "reference box of frame t: the tracker's previous result (protocol) or the previous GT",
               Check::one_of({"previous_result", "previous_gt"}))
        .field("output", &Plain::output, "", "output folder (--out overrides)", Check::non_empty())
        .field("seed", &Plain::seed, "", "default seed of every cue variant's draws")
        .field("on_error", &Plain::on_error, "", "skip: a failing tracklet is recorded and scored 0; fail: it stops the run",
               Check::one_of({"skip", "fail"}))
        .block("breakdowns", &Plain::breakdowns, contracts::breakdowns_schema());
    return p;
  }();
  return s;
}

struct VariantFields {
  std::string label;
  bool cues = false;
  std::string masks = "files", resolution;
  std::string virtual_points = "generated", virtual_points_missing = "error";
  double virtual_points_min_score = 0.0;
};

const params::Schema<VariantFields>& variant_schema() {
  static const params::Schema<VariantFields> s = [] {
    params::Schema<VariantFields> v;
    v.field("label", &VariantFields::label, "", "the records' variant name (default cues-off / cues-on)")
        .field("cues", &VariantFields::cues, "", "add the virtual cues to every frame")
        .field("masks", &VariantFields::masks, "",
               "mask source: the dataset's mask files (files), a mask set, the segmentor run on the images at a smaller size "
               "(files@WxH, e.g. files@800x450), oracle masks from the GT boxes (oracle), a COCO results file (coco:FILE) or PNG "
               "instance images (png:DIR)")
        .field("resolution", &VariantFields::resolution, "",
               "masks resized down to WIDTHxHEIGHT (empty: the images' own, or a mask set's size)")
        .field("virtual_points", &VariantFields::virtual_points, "",
               "generated (from the masks), or read from the MVP / MVCTrack release's files: mvp (each scan's "
               "samples/LIDAR_TOP_VIRTUAL/<scan>.pkl.npy) or mvp:DIR")
        .field("virtual_points_missing", &VariantFields::virtual_points_missing, "",
               "files: a keyframe without its file is an error (error) or has no cues, counted (none)",
               params::Check::one_of({"error", "none"}))
        .field("virtual_points_min_score", &VariantFields::virtual_points_min_score, "",
               "files: rows whose mask score is lower are dropped (0: keep all, as the release does)", params::Range::between(0, 1));
    return v;
  }();
  return s;
}

// A run label: the one rule of the records (contracts::label_problem).
void check_name(const Value& v, const std::string& name) {
  if (const std::string problem = contracts::label_problem(name); !problem.empty()) v.fail(problem);
}

// Parameters of a tracker, read by its own schema; errors get the key path inside the config.
nlohmann::json normalise_params(const trackers::TrackerSpec& spec, const Value& v) {
  try {
    return spec.normalise(v.json(), v.file());
  } catch (const InputError& e) {
    throw InputError(e.file(), v.path() + (e.where().empty() ? "" : "." + e.where()), e.problem());
  }
}

TrackerRun read_tracker(const Value& v) {
  v.expect_object();
  v.allow_only({"name", "label", "params", "runs_with"});
  TrackerRun t;
  const Value name = v.at("name");
  t.name = name.as<std::string>();
  const trackers::TrackerSpec& spec = trackers::registry().at(t.name, v.file(), name.path());
  t.label = t.name;
  if (const auto label = v.find("label")) {
    t.label = label->as<std::string>();
    check_name(*label, t.label);
  }
  const nlohmann::json empty = nlohmann::json::object();
  if (const auto p = v.find("params")) {
    p->expect_object();
    t.params = normalise_params(spec, *p);
  } else {
    t.params = normalise_params(spec, Value(empty, v.file(), v.path_of("params")));
  }
  if (const auto list = v.find("runs_with")) t.runs_with_labels = list->as<std::vector<std::string>>();  // empty: every variant
  return t;
}

CueVariant read_variant(const Value& v, std::uint64_t seed) {
  v.expect_object();
  std::vector<std::string> known = variant_schema().keys();
  known.push_back("config");
  v.allow_only(known);
  nlohmann::json plain = v.json();
  plain.erase("config");
  const VariantFields f = variant_schema().read(Value(plain, v.file(), v.path()));
  CueVariant c;
  c.cues = f.cues;
  c.label = f.label.empty() ? (f.cues ? "cues-on" : "cues-off") : f.label;
  if (!f.label.empty()) check_name(v.at("label"), f.label);
  try {
    c.masks = masks::MaskSource::parse(f.masks, v.path_of("masks"));
  } catch (const InputError& e) {
    throw InputError(e.file().empty() ? v.file() : e.file(), e.where(), e.problem());
  }
  c.resolution = f.resolution;
  if (!f.resolution.empty()) {
    try {
      c.masks.set_resolution(f.resolution, v.path_of("resolution"));
    } catch (const InputError& e) {
      throw InputError(v.file(), e.where(), e.problem());
    }
  }
  c.config.seed = seed;
  if (const auto block = v.find("config")) {
    block->expect_object();
    cues::cue_config_schema().read(*block, c.config);
  }
  if (!c.cues && (v.has("config") || v.has("masks") || v.has("resolution") || v.has("virtual_points")))
    v.fail("a variant with cues off takes no config, masks, resolution or virtual_points");
  try {
    c.points = cues::VirtualPoints::parse(f.virtual_points, v.path_of("virtual_points"));
  } catch (const InputError& e) {
    throw InputError(e.file().empty() ? v.file() : e.file(), e.where(), e.problem());
  }
  if (c.points.from_files()) {
    for (const char* key : {"config", "masks", "resolution"})
      if (v.has(key))
        v.fail_at(key, std::string("virtual points read from files take no ") + key +
                           " (the files hold the cues as their generator made them)");
    c.points.missing_none = f.virtual_points_missing == "none";
    c.points.min_score = f.virtual_points_min_score;
  } else {
    for (const char* key : {"virtual_points_missing", "virtual_points_min_score"})
      if (v.has(key)) v.fail_at(key, "applies to virtual points read from files only (virtual_points mvp or mvp:DIR)");
  }
  return c;
}

}  // namespace

bool TrackerRun::runs_with(const std::string& variant_label) const {
  return runs_with_labels.empty() || std::find(runs_with_labels.begin(), runs_with_labels.end(), variant_label) != runs_with_labels.end();
}

std::size_t ExperimentConfig::run_count() const {
  std::size_t n = 0;
  for (const TrackerRun& t : trackers)
    for (const CueVariant& v : variants) n += t.runs_with(v.label);
  return n;
}

bool ExperimentConfig::any_points() const {
  for (const TrackerRun& t : trackers)
    if (const auto* spec = trackers::registry().find(t.name); spec == nullptr || spec->uses_points) return true;
  return false;
}

std::string reference_mode_name(ReferenceMode mode) {
  return mode == ReferenceMode::previous_result ? "previous_result" : "previous_gt";
}

ReferenceMode parse_reference_mode(const std::string& text, const std::string& file, const std::string& where) {
  if (text == "previous_result") return ReferenceMode::previous_result;
  if (text == "previous_gt") return ReferenceMode::previous_gt;
  throw InputError(file, where, "expected previous_result or previous_gt, got " + quote_for_error(text));
}

std::vector<std::pair<std::string, std::string>> run_vars(const TrackerRun& tracker, const CueVariant& variant,
                                                          ReferenceMode reference) {
  const bool on = variant.cues;
  const bool made = on && !variant.points.from_files();  // generated: the generator's settings apply
  std::vector<std::pair<std::string, std::string>> vars{
      {"association", made ? variant.config.association : "-"},
      {"cues", on ? "on" : "off"},
      {"lambda", made ? std::to_string(variant.config.lambda) : "-"},
      {"masks", made ? variant.masks.name() : "-"},
      {"reference", reference_mode_name(reference)},
      {"resolution", made ? variant.masks.resolution_name() : "-"},  // the masks': a resolution, else a mask set's size, else native
      {"strategy", made ? std::to_string(variant.config.strategy) : "-"},
      {"tracker", tracker.label},
      {"virtual_points", on ? variant.points.name() : "-"},
  };
  std::sort(vars.begin(), vars.end());
  return vars;
}

ExperimentConfig read_experiment_config(const nlohmann::json& j, const std::string& file) {
  const Value root(j, file);
  root.expect_object();
  std::vector<std::string> known = plain_schema().keys();
  for (const char* k : {"dataset", "trackers", "variants", "report"}) known.emplace_back(k);
  root.allow_only(known);
  nlohmann::json plain_json = j;
  for (const char* k : {"dataset", "trackers", "variants", "report"}) plain_json.erase(k);
  const Plain plain = plain_schema().read(Value(plain_json, file));

  ExperimentConfig c;
  DatasetBlock data;
  if (const auto block = root.find("dataset")) dataset_schema().read(*block, data);
  c.dataroot = data.dataroot;
  c.version = data.version;
  // The selection's names are checked here, so the error names the config and its key.
  const Value plain_value(plain_json, file);
  if (const std::string problem = contracts::split_name_problem(plain.split); !problem.empty()) plain_value.fail_at("split", problem);
  for (std::size_t i = 0; i < plain.categories.size(); ++i) {
    if (plain.categories[i] == "all" && plain.categories.size() == 1) break;
    if (const std::string problem = contracts::category_name_problem(plain.categories[i]); !problem.empty())
      plain_value.fail_at("categories[" + std::to_string(i) + "]", problem);
  }
  c.split = plain.split;
  c.scenes = plain.scenes;
  c.categories = plain.categories;
  c.reference = parse_reference_mode(plain.reference, file, "reference");
  c.breakdowns = plain.breakdowns;
  c.output = plain.output;
  c.seed = plain.seed;
  c.on_error = plain.on_error == "fail" ? OnError::fail : OnError::skip;

  const Value list = root.at("trackers");
  list.expect_array();
  if (list.size() == 0) list.fail("needs at least one tracker");
  std::set<std::string> labels;
  for (std::size_t i = 0; i < list.size(); ++i) {
    c.trackers.push_back(read_tracker(list.at(i)));
    if (!labels.insert(c.trackers.back().label).second)
      list.at(i).fail("tracker label '" + c.trackers.back().label + "' used twice (give each a distinct \"label\")");
  }
  if (const auto variants = root.find("variants")) {
    variants->expect_array();
    if (variants->size() == 0) variants->fail("needs at least one variant (or leave it out: cues off)");
    std::set<std::string> names;
    for (std::size_t i = 0; i < variants->size(); ++i) {
      c.variants.push_back(read_variant(variants->at(i), c.seed));
      if (!names.insert(c.variants.back().label).second)
        variants->at(i).fail("variant label '" + c.variants.back().label + "' used twice (give each a distinct \"label\")");
    }
  } else {
    CueVariant off;
    off.label = "cues-off";
    c.variants.push_back(std::move(off));
  }
  // Each tracker's variant labels name variants of this config, once each.
  for (std::size_t i = 0; i < c.trackers.size(); ++i) {
    std::set<std::string> seen;
    for (std::size_t k = 0; k < c.trackers[i].runs_with_labels.size(); ++k) {
      const std::string& label = c.trackers[i].runs_with_labels[k];
      const Value item = list.at(i).at("runs_with").at(k);
      if (!seen.insert(label).second) item.fail("variant " + quote_for_error(label) + " listed twice");
      const bool known_label =
          std::any_of(c.variants.begin(), c.variants.end(), [&](const CueVariant& cv) { return cv.label == label; });
      if (!known_label) {
        std::string names;
        for (const CueVariant& cv : c.variants) names += (names.empty() ? "" : ", ") + cv.label;
        item.fail("no variant " + quote_for_error(label) + " in this config (variants: " + names + ")");
      }
    }
  }
  if (const auto block = root.find("report")) c.report = read_report(*block, c.trackers, c.variants);
  return c;
}

nlohmann::json to_json(const ExperimentConfig& c) {
  nlohmann::json j;
  j["dataset"] = {{"dataroot", c.dataroot}, {"version", c.version}};
  j["split"] = c.split;
  j["scenes"] = c.scenes;
  j["categories"] = c.categories;
  j["trackers"] = nlohmann::json::array();
  for (const TrackerRun& t : c.trackers)
    j["trackers"].push_back({{"name", t.name}, {"label", t.label}, {"params", t.params}, {"runs_with", t.runs_with_labels}});
  j["variants"] = nlohmann::json::array();
  for (const CueVariant& v : c.variants) {
    nlohmann::json e = {{"label", v.label}, {"cues", v.cues}};
    if (v.cues && v.points.from_files()) {
      e["virtual_points"] = v.points.name();
      e["virtual_points_missing"] = v.points.missing_none ? "none" : "error";
      e["virtual_points_min_score"] = v.points.min_score;
    } else if (v.cues) {
      e["masks"] = v.masks.name();
      e["resolution"] = v.resolution;
      e["config"] = cues::to_json(v.config);
    }
    j["variants"].push_back(std::move(e));
  }
  j["reference"] = reference_mode_name(c.reference);
  j["breakdowns"] = contracts::breakdowns_schema().to_json(c.breakdowns);
  j["report"] = contracts::report_settings_schema().to_json(c.report);
  j["report"]["paper_names"] = c.report.paper_names;
  j["output"] = c.output;
  j["seed"] = c.seed;
  j["on_error"] = c.on_error == OnError::fail ? "fail" : "skip";
  return j;
}

}  // namespace sot::runner

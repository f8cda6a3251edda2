// The training config and its reader (no torch: `sotbench train --print-config` and the config
// checks do not load the module).
#include "src/training/train.hpp"

#include "src/contracts/protocol.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/masks/mask_source.hpp"

namespace sot::training {

const params::Schema<TrainConfig>& train_config_schema() {
  using params::Check;
  using params::Range;
  static const params::Schema<TrainConfig> schema = [] {
    params::Schema<TrainData> d;
    d.required("dataroot", &TrainData::dataroot, "path", "dataset root", Check::non_empty())
        .field("version", &TrainData::version, "", "version folder", Check::non_empty())
        .field("split", &TrainData::split, "", "split whose tracklets give the pairs (a key of configs/nuscenes_splits.json, or all)",
               Check::non_empty())
        .field("categories", &TrainData::categories, "", "tracking categories; [] = all seven (one model, the category an input)",
               Check::one_of(contracts::protocol_names().tracking_categories))
        .field("max_pairs", &TrainData::max_pairs, "", "0 = every pair; else a seeded subset of this size", Range::between(0, 100000000))
        .field("min_target_points", &TrainData::min_target_points, "",
               "a pair needs the current annotation to hold at least this many LiDAR points", Range::between(0, 1000000));
    params::Schema<TrainCues> c;
    c.field("enabled", &TrainCues::enabled, "", "train on raw points + virtual cues")
        .field("masks", &TrainCues::masks, "",
               "mask source of the cues: files, files@WxH (a mask set: the segmentor run at that image size) or oracle",
               Check::non_empty())
        .block("config", &TrainCues::config, cues::cue_config_schema())
        .field("virtual_points", &TrainCues::virtual_points, "",
               "generated (from the masks), or the MVP / MVCTrack release's files: mvp (samples/LIDAR_TOP_VIRTUAL/) or mvp:DIR")
        .field("virtual_points_missing", &TrainCues::virtual_points_missing, "",
               "files: a keyframe without its file is an error (error) or has no cues (none)", Check::one_of({"error", "none"}))
        .field("virtual_points_min_score", &TrainCues::virtual_points_min_score, "",
               "files: rows whose mask score is lower are dropped (0: keep all)", Range::between(0.0, 1.0))
        .rule([](const TrainCues& t, const params::Value& v) {
          // The dataset's own masks only (no results file or PNG folder in a training config).
          if (t.masks != "files" && t.masks != "oracle" && t.masks.rfind("files@", 0) != 0)
            v.fail_at("masks", "expected files, files@WxH or oracle, got " + quote_for_error(t.masks));
          try {
            (void)masks::MaskSource::parse(t.masks, "masks");
          } catch (const InputError& e) {
            v.fail_at("masks", e.problem());
          }
        });
    params::Schema<TrainConfig> s;
    s.field("model", &TrainConfig::model, "", "model to train", Check::one_of({"p2p-lite", "m2track-lite"}))
        .required("out", &TrainConfig::out, "path",
                  "output folder: weights.pt, checkpoint.pt, loss.csv, loss.png, config.json", Check::non_empty())
        .block("data", &TrainConfig::data, d)
        .block("cues", &TrainConfig::cues, c)
        .field("points", &TrainConfig::points, "", "points sampled per frame", Range::between(1, 65536))
        .field("batch", &TrainConfig::batch, "", "pairs per step", Range::between(1, 65536))
        .field("epochs", &TrainConfig::epochs, "", "passes over the pairs", Range::between(1, 100000))
        .field("max_steps", &TrainConfig::max_steps, "", "0 = epochs x steps per epoch; else stop after this many steps",
               Range::between(0, 100000000))
        .field("lr", &TrainConfig::lr, "", "Adam learning rate at step 1 (M2Track's nuScenes config: 1e-3)", Range::between(1e-9, 1.0))
        .field("lr_final", &TrainConfig::lr_final, "", "learning rate at the last step (cosine decay from lr)", Range::between(0.0, 1.0))
        .field("beta1", &TrainConfig::beta1, "", "Adam's first-moment decay (M2Track: 0.5; the second is 0.999)", Range::between(0.0, 0.999))
        .field("weight_decay", &TrainConfig::weight_decay, "", "decoupled weight decay (AdamW)", Range::between(0.0, 1.0))
        .field("exact_fraction", &TrainConfig::exact_fraction, "", "share of pairs whose reference is the previous GT box itself",
               Range::between(0.0, 1.0))
        .field("jitter_xy_m", &TrainConfig::jitter_xy_m, "m", "the others: reference offset along the box's x and y, triangular on +-",
               Range::between(0.0, 10.0))
        .field("jitter_z_m", &TrainConfig::jitter_z_m, "m", "reference offset along z, triangular on +-", Range::between(0.0, 10.0))
        .field("jitter_yaw_deg", &TrainConfig::jitter_yaw_deg, "deg", "reference yaw offset, triangular on +-", Range::between(0.0, 180.0))
        .field("flip", &TrainConfig::flip, "", "mirror half of the pairs left-right (the box's y axis)")
        .field("yaw_weight", &TrainConfig::yaw_weight, "", "m2track-lite: weight of the yaw terms (per radian, against metres)",
               Range::between(0.0, 1000.0))
        .field("seg_weight", &TrainConfig::seg_weight, "", "m2track-lite: weight of the segmentation loss", Range::between(0.0, 1000.0))
        .field("state_weight", &TrainConfig::state_weight, "", "weight of the static / moving loss", Range::between(0.0, 1000.0))
        .field("moving_threshold_m", &TrainConfig::moving_threshold_m, "m",
               "the target is moving when its centre moved more than this between the two frames", Range::between(0.0, 100.0))
        .field("seed", &TrainConfig::seed, "", "initial weights, pair order, jitter and point draws")
        .field("threads", &TrainConfig::threads, "", "torch threads while training (results identical for a fixed count)",
               Range::between(1, 1024))
        .field("checkpoint_every", &TrainConfig::checkpoint_every, "", "steps between checkpoints (one is also written at the end)",
               Range::between(1, 100000000));
    return s;
  }();
  return schema;
}

cues::VirtualPoints TrainCues::points() const {
  cues::VirtualPoints p = cues::VirtualPoints::parse(virtual_points, "cues.virtual_points");
  p.missing_none = virtual_points_missing == "none";
  p.min_score = virtual_points_min_score;
  return p;
}

TrainConfig read_train_config(const nlohmann::json& j, const std::string& file) {
  TrainConfig c = train_config_schema().read(j, file);
  // The split's name is checked here, so the error names the config and its key.
  if (const std::string problem = contracts::split_name_problem(c.data.split); !problem.empty()) throw InputError(file, "data.split", problem);
  const cues::VirtualPoints points = cues::VirtualPoints::parse(c.cues.virtual_points, "cues.virtual_points");  // checks the folder
  const nlohmann::json* block = j.is_object() && j.contains("cues") ? &j.at("cues") : nullptr;
  const auto given = [&](const char* key) { return block && block->is_object() && block->contains(key); };
  for (const char* key : {"masks", "config"})
    if (points.from_files() && given(key))
      throw InputError(file, std::string("cues.") + key, "does not apply to virtual points read from files (the files hold the cues)");
  for (const char* key : {"virtual_points_missing", "virtual_points_min_score"})
    if (!points.from_files() && given(key))
      throw InputError(file, std::string("cues.") + key, "applies to virtual points read from files only (virtual_points mvp or mvp:DIR)");
  return c;
}

}  // namespace sot::training

#pragma once
// Training of the learned trackers (`sotbench train`, README.md here; the networks and their
// inputs are src/trackers/learned): pairs of consecutive frames
// of a split's tracklets, the reference the previous ground-truth box, exact for some pairs and
// jittered like a tracker's own errors for the rest (after Open3DSOT's getOffsetBB), mirrored
// left-right at random; Adam with a cosine learning-rate decay; smooth-L1 losses on the recentre,
// the motion of moving targets and the gated box, a moving / static cross-entropy (+ the
// segmentation for m2track-lite); seeded, with a loss log, a loss-curve PNG and atomic checkpoints
// that `--resume` continues. No torch in this header.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/core/params.hpp"
#include "src/cues/config.hpp"
#include "src/cues/virtual_points.hpp"

namespace sot::training {

struct TrainData {
  std::string dataroot;                  ///< dataset root (required)
  std::string version = "v1.0-trainval"; ///< version folder
  std::string split = "train_track";     ///< split whose tracklets give the pairs ("all" for every scene)
  std::vector<std::string> categories;   ///< tracking categories; empty = all seven (one model, the category an input)
  int max_pairs = 0;                     ///< 0 = every pair; else a seeded subset of this size
  int min_target_points = 0;             ///< a pair needs the current annotation to have at least this many LiDAR points
};

struct TrainCues {
  bool enabled = false;         ///< train on raw points + virtual cues
  std::string masks = "files";  ///< files | files@WxH (a mask set) | oracle
  cues::CueConfig config;       ///< the cue generator's parameters (src/cues/README.md)
  std::string virtual_points = "generated";  ///< generated | mvp | mvp:DIR (virtual points read from files: masks and config unused)
  std::string virtual_points_missing = "error";  ///< files: error | none
  double virtual_points_min_score = 0.0;         ///< files: rows with a lower score are dropped
  /// `virtual_points` and its settings, read (read_train_config).
  cues::VirtualPoints points() const;
};

struct TrainConfig {
  std::string model = "p2p-lite";  ///< p2p-lite | m2track-lite
  std::string out;                 ///< output folder (required): weights.pt, checkpoint.pt, loss.csv, loss.png, config.json
  TrainData data;
  TrainCues cues;
  int points = 256;                ///< points sampled per frame
  int batch = 100;                 ///< pairs per step (M2Track's nuScenes config)
  int epochs = 1;                  ///< passes over the pairs
  int max_steps = 0;               ///< 0 = epochs x steps per epoch; else stop after this many steps
  double lr = 1e-3;                ///< Adam learning rate at step 1 (M2Track's nuScenes config)
  double lr_final = 1e-5;          ///< the learning rate at the last step (cosine decay from lr)
  double beta1 = 0.5;              ///< Adam's first-moment decay (M2Track's nuScenes config: 0.5, 0.999)
  double weight_decay = 0.0;       ///< decoupled weight decay (AdamW)
  double exact_fraction = 0.25;    ///< share of pairs whose reference is the previous GT box itself
  double jitter_xy_m = 1.0;        ///< [m] the others: offset along the box's x and y, triangular on +-
  double jitter_z_m = 0.0;         ///< [m] offset along z, triangular on +-
  double jitter_yaw_deg = 10.0;    ///< [deg] yaw offset, triangular on +-
  bool flip = true;                ///< mirror half of the pairs left-right (the box's y axis)
  double yaw_weight = 5.0;         ///< m2track-lite: weight of the yaw terms [per rad] against metres
  double seg_weight = 1.0;         ///< m2track-lite: weight of the segmentation loss
  double state_weight = 1.0;       ///< weight of the static / moving loss
  double moving_threshold_m = 0.15;  ///< [m] the target is "moving" when its centre moved more between the frames
  std::uint64_t seed = 0;          ///< initial weights, pair order, jitter, point draws
  int threads = 2;                 ///< torch intra-op threads during training (results are identical for a fixed count)
  int checkpoint_every = 200;      ///< steps between checkpoints (and at the end)
};

const params::Schema<TrainConfig>& train_config_schema();
/// Reads a config file's JSON; InputError naming `file` and the key.
TrainConfig read_train_config(const nlohmann::json& j, const std::string& file);

struct TrainProgress {
  std::string phase;          ///< "loading" or "training"
  long done = 0, total = 0;   ///< keyframes loaded / steps done
  int epoch = 0;
  double loss = 0;            ///< this step's loss
  double pairs_per_second = 0;
};

struct TrainOptions {
  bool resume = false;        ///< continue from out/checkpoint.pt (its config must be the same); a new or empty out starts
  int stop_after_step = 0;    ///< > 0: stop (as if killed) after this step's checkpoint; tests
  std::function<void(const TrainProgress&)> progress;
};

struct TrainResult {
  long pairs = 0;             ///< training pairs
  long steps = 0;             ///< steps done in total (with those before a resume)
  int start_step = 0;         ///< 0, or the checkpoint's step when resumed
  std::vector<double> losses; ///< per step, from step 1 (with those before a resume)
  double seconds_loading = 0, seconds_training = 0;  ///< this run
  double pairs_per_second = 0;  ///< training throughput of this run (wall time)
  double cpu_seconds_training = 0;  ///< process CPU time of the training steps of this run (all threads)
  std::string weights;        ///< the weights file written (out/weights.pt)
  /// The trained network's composed motion (batch x 4) on the first batch of epoch 0 (probe_rows x
  /// probe_context, on one torch thread): what a save -> load must reproduce.
  std::vector<float> probe_rows, probe_context, probe_motion;
  int probe_batch = 0;
};

/// Trains. InputError for bad data or config (naming the file), a checkpoint of another config,
/// an out folder that already holds a training without `resume`, no training pairs.
TrainResult train(const TrainConfig& config, const std::string& config_file, const TrainOptions& options = {});

}  // namespace sot::training

// `sotbench train`'s work (in the learned trackers' module, training_api.hpp): the training pairs, the batches, the losses, the checkpoints.
#include "src/training/train.hpp"

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <map>
#include <numbers>
#include <sstream>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "datasets/nuscenes/dataset.hpp"
#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/splitmix.hpp"
#include "src/core/transform.hpp"
#include "src/core/zip_checksums.hpp"
#include "src/cues/cache.hpp"
#include "src/cues/generator.hpp"
#include "src/cues/keyframe_cues.hpp"
#include "src/masks/mask_source.hpp"
#include "src/trackers/learned/nets.hpp"
#include "src/training/loss_plot.hpp"
#include "src/training/training_api.hpp"

namespace sot::training {

using namespace sot::trackers::learned;

namespace {

/// One training pair: the points near the previous box in both frames (global frame) and the
/// ground truth the runner would hold.
struct TrainingPair {
  Token tracklet;
  Token sample;           ///< the current frame's sample (seeds the point draws)
  std::string category;
  Eigen::Vector3d wlh;    ///< the tracklet's first box size (what a tracker keeps)
  Box prev_gt, cur_gt;
  std::size_t prev_keyframe = 0, cur_keyframe = 0;  ///< the dataset's keyframes of the two frames
  Eigen::Matrix3Xf prev_points, cur_points;  ///< float: half the memory (cast back per batch)
  std::vector<contracts::PointSource> prev_source, cur_source;
};

std::uint64_t mix(std::uint64_t a, std::uint64_t b) { return splitmix64(a ^ splitmix64(b)); }

/// Uniform in [0, 1) from a splitmix state (advanced).
double uniform01(std::uint64_t& state) {
  state = splitmix64(state);
  return static_cast<double>(state >> 11) * 0x1.0p-53;
}

/// Triangular on (-1, 1), mode 0: the mean of two uniforms on (-1, 1). A tracker's errors are
/// mostly small, sometimes large.
double triangular_pm1(std::uint64_t& state) { return uniform01(state) + uniform01(state) - 1.0; }

/// The pairs of consecutive frames of the split's tracklets, points not yet loaded.
std::vector<TrainingPair> make_pairs(const contracts::TrackletSet& set, const TrainConfig& c) {
  std::vector<TrainingPair> pairs;
  for (const contracts::Tracklet& t : set.tracklets)
    for (std::size_t i = 1; i < t.frames.size(); ++i) {
      if (t.frames[i].num_lidar_pts < c.data.min_target_points) continue;
      TrainingPair p;
      p.tracklet = t.instance_token;
      p.sample = t.frames[i].sample_token;
      p.category = t.category;
      p.wlh = t.frames[0].gt_box.wlh;
      p.prev_gt = t.frames[i - 1].gt_box;
      p.cur_gt = t.frames[i].gt_box;
      p.prev_keyframe = t.frames[i - 1].keyframe;
      p.cur_keyframe = t.frames[i].keyframe;
      pairs.push_back(std::move(p));
    }
  if (c.data.max_pairs > 0 && static_cast<int>(pairs.size()) > c.data.max_pairs) {
    const std::vector<int> keep = sample_indices(static_cast<int>(pairs.size()), c.data.max_pairs, mix(c.seed, 0x70616972));
    std::vector<int> sorted = keep;
    std::sort(sorted.begin(), sorted.end());
    std::vector<TrainingPair> subset;
    for (const int k : sorted) subset.push_back(std::move(pairs[static_cast<std::size_t>(k)]));
    pairs = std::move(subset);
  }
  return pairs;
}

/// Keeps, in their order, the points that the search region of any jittered reference box can
/// hold: in the previous GT box's frame (the reference is that box moved by the jitter, make_batch)
/// the region's half extents grown by the jitter, xy also by the yaw jitter's turn of the other
/// axis, plus 1 cm. So each batch crops exactly the points it would crop from the whole scan, and
/// a pair keeps a few hundred points instead of every point of a sphere around it.
void keep_for_jitter(const contracts::Frame& frame, const Box& previous, const SearchRegion& region, const TrainConfig& c,
                     Eigen::Matrix3Xf& kept, std::vector<contracts::PointSource>& source) {
  const Eigen::Matrix3Xd& xyz = frame.points.xyz;
  const Eigen::Vector3d half = region.hi.cwiseAbs().cwiseMax(region.lo.cwiseAbs());
  const double yaw = c.jitter_yaw_deg * std::numbers::pi / 180.0;
  const double turn = yaw >= std::numbers::pi / 2 ? 1.0 : std::sin(yaw);
  constexpr double kSlack = 0.01;  // [m] rounding of the batches' own transform
  const Eigen::Vector3d bound(half.x() + turn * half.y() + c.jitter_xy_m + kSlack,
                              half.y() + turn * half.x() + c.jitter_xy_m + kSlack,
                              half.z() + c.jitter_z_m + kSlack);
  // z: the yaw jitter turns about z, so the region's floor (above the ground) holds as it is.
  const double z_lo = region.lo.z() - c.jitter_z_m - kSlack, z_hi = region.hi.z() + c.jitter_z_m + kSlack;
  const double reach2 = bound.head<2>().squaredNorm() + bound.z() * bound.z();
  const Eigen::Matrix3d rt = previous.orientation.toRotationMatrix().transpose();
  kept.resize(3, xyz.cols());
  source.clear();
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < xyz.cols(); ++i) {
    const Eigen::Vector3d d = xyz.col(i) - previous.center;
    if (d.squaredNorm() > reach2) continue;  // cheap rejection of most of the scan
    const Eigen::Vector3d local = rt * d;
    if (std::abs(local.x()) <= bound.x() && std::abs(local.y()) <= bound.y() && local.z() >= z_lo && local.z() <= z_hi) {
      kept.col(k++) = xyz.col(i).cast<float>();
      source.push_back(frame.source.size() == static_cast<std::size_t>(xyz.cols()) ? frame.source[static_cast<std::size_t>(i)]
                                                                                   : contracts::PointSource::raw);
    }
  }
  kept.conservativeResize(3, k);
}

/// Loads each needed keyframe once (with its cues when enabled) and keeps, per pair, the points
/// of both frames that a jittered reference box's search region can hold (keep_for_jitter).
void load_points(const contracts::Dataset& dataset, const contracts::TrackletSet& set, std::vector<TrainingPair>& pairs,
                 const TrainConfig& c, ModelKind kind, const TrainOptions& options) {
  std::map<std::size_t, std::vector<std::pair<std::size_t, bool>>> users;  // keyframe -> (pair, is current)
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    users[pairs[i].prev_keyframe].push_back({i, false});
    users[pairs[i].cur_keyframe].push_back({i, true});
  }
  std::vector<std::string> scenes;
  for (const contracts::Tracklet& t : set.tracklets)
    if (std::find(scenes.begin(), scenes.end(), t.scene_name) == scenes.end()) scenes.push_back(t.scene_name);
  const masks::MaskSource source = masks::MaskSource::parse(c.cues.masks, "cues.masks");
  const cues::VirtualPoints points = c.cues.points();
  long done = 0;
  for (const contracts::Keyframe& k : dataset.keyframes(scenes)) {
    const auto it = users.find(k.keyframe);
    if (it == users.end()) continue;
    contracts::Frame f = dataset.frame(k.keyframe, true);
    if (c.cues.enabled) cues::append_cues(f, cues::keyframe_cues(f, {&dataset, k.keyframe}, source, points, c.cues.config));
    for (const auto& [index, is_current] : it->second) {
      TrainingPair& p = pairs[index];
      keep_for_jitter(f, p.prev_gt, search_region(kind, p.category, p.wlh), c, is_current ? p.cur_points : p.prev_points,
                      is_current ? p.cur_source : p.prev_source);
    }
    ++done;
    if (options.progress) options.progress({"loading", done, static_cast<long>(users.size()), 0, 0, 0});
  }
}

/// The tensors of one batch. Targets in the reference box frame: `recentre` the previous GT
/// centre (x, y), `motion` the previous-to-current GT motion (x, y, yaw), `final` the current GT
/// centre (x, y).
struct Batch {
  std::vector<float> rows, context, recentre, motion, final, valid, moving;
  std::vector<std::int64_t> seg;  ///< per row: 1 inside the frame's ground-truth box
  int size = 0;
};

Batch make_batch(const std::vector<TrainingPair>& pairs, const std::vector<int>& order, int first, int count,
                 const TrainConfig& c, ModelKind kind, int epoch) {
  Batch b;
  b.size = count;
  const double yaw_range = c.jitter_yaw_deg * std::numbers::pi / 180.0;
  for (int j = 0; j < count; ++j) {
    const int index = order[static_cast<std::size_t>(first + j)];
    const TrainingPair& p = pairs[static_cast<std::size_t>(index)];
    // Open3DSOT's getOffsetBB: the reference is the previous GT box, moved by a random offset
    // unless the pair is one of the exact ones.
    std::uint64_t state = mix(mix(c.seed, static_cast<std::uint64_t>(epoch)), static_cast<std::uint64_t>(index));
    Eigen::Vector4d offset = Eigen::Vector4d::Zero();
    if (uniform01(state) >= c.exact_fraction)
      offset = {c.jitter_xy_m * triangular_pm1(state), c.jitter_xy_m * triangular_pm1(state), c.jitter_z_m * triangular_pm1(state),
                yaw_range * triangular_pm1(state)};
    const bool flip = c.flip && uniform01(state) < 0.5;
    Box reference = apply_motion(p.prev_gt, offset);
    reference.wlh = p.wlh;
    const SearchRegion region = search_region(kind, p.category, p.wlh);
    LocalCloud prev_local = crop_to_box_frame(reference, p.prev_points.cast<double>(), p.prev_source, region);
    LocalCloud cur_local = crop_to_box_frame(reference, p.cur_points.cast<double>(), p.cur_source, region);
    const auto local_box = [&](const Box& gt) {
      Box l;
      l.center = reference.to_local(gt.center);
      l.orientation = reference.orientation.conjugate() * gt.orientation;
      l.wlh = gt.wlh;
      return l;
    };
    const Box prev_box = local_box(p.prev_gt), cur_box = local_box(p.cur_gt);
    // Segmentation labels from the unmirrored points, then the mirror (the crop and the mask are
    // symmetric in y, so a mirrored pair is a pair of the mirrored world).
    std::vector<std::uint8_t> prev_in(static_cast<std::size_t>(prev_local.size())), cur_in(static_cast<std::size_t>(cur_local.size()));
    for (Eigen::Index i = 0; i < prev_local.size(); ++i) prev_in[static_cast<std::size_t>(i)] = prev_box.contains(prev_local.xyz.col(i));
    for (Eigen::Index i = 0; i < cur_local.size(); ++i) cur_in[static_cast<std::size_t>(i)] = cur_box.contains(cur_local.xyz.col(i));
    const double sign = flip ? -1.0 : 1.0;
    if (flip) {
      prev_local.xyz.row(1) *= -1.0;
      cur_local.xyz.row(1) *= -1.0;
    }
    const std::uint64_t seed = frame_seed(state, p.tracklet, p.sample);
    const std::vector<int> used_prev = append_frame_rows(b.rows, prev_local, c.points, true, p.wlh, seed);
    const std::vector<int> used_cur = append_frame_rows(b.rows, cur_local, c.points, false, p.wlh, seed ^ 1u);
    const auto label = [&](const std::vector<int>& used, const std::vector<std::uint8_t>& inside) {
      for (const int u : used) {
        b.valid.push_back(u < 0 ? 0.0f : 1.0f);
        b.seg.push_back(u >= 0 && inside[static_cast<std::size_t>(u)] ? 1 : 0);
      }
    };
    label(used_prev, prev_in);
    label(used_cur, cur_in);
    const Eigen::Vector3d step = cur_box.center - prev_box.center;
    const double dyaw = wrap_angle(p.cur_gt.yaw() - p.prev_gt.yaw());
    b.recentre.insert(b.recentre.end(), {static_cast<float>(prev_box.center.x()), static_cast<float>(sign * prev_box.center.y())});
    b.motion.insert(b.motion.end(), {static_cast<float>(step.x()), static_cast<float>(sign * step.y()), static_cast<float>(sign * dyaw)});
    b.final.insert(b.final.end(), {static_cast<float>(cur_box.center.x()), static_cast<float>(sign * cur_box.center.y())});
    const std::vector<float> context = pair_context(p.category, p.wlh);
    b.context.insert(b.context.end(), context.begin(), context.end());
    b.moving.push_back((p.cur_gt.center - p.prev_gt.center).norm() > c.moving_threshold_m ? 1.0f : 0.0f);
  }
  return b;
}

torch::Tensor tensor_of(std::vector<float>& v, std::vector<std::int64_t> shape) { return torch::from_blob(v.data(), shape, torch::kFloat); }

struct Losses {
  torch::Tensor total;
  double recentre = 0, motion = 0, box = 0, seg = 0, state = 0;
};

/// Smooth-L1 per pair summed over the last axis ([B, K] -> [B]).
torch::Tensor smooth_l1_rows(const torch::Tensor& a, const torch::Tensor& b) {
  return torch::smooth_l1_loss(a, b, torch::Reduction::None).sum(1);
}

Losses losses(LearnedNet& net, Batch& b, const TrainConfig& c) {
  namespace F = torch::nn::functional;
  const std::int64_t n2 = 2 * c.points;
  const torch::Tensor rows = tensor_of(b.rows, {b.size, n2, kPointChannels});
  const torch::Tensor context = tensor_of(b.context, {b.size, kContextChannels});
  const torch::Tensor recentre = tensor_of(b.recentre, {b.size, 2}), motion = tensor_of(b.motion, {b.size, 3});
  const torch::Tensor final_xy = tensor_of(b.final, {b.size, 2}), moving = tensor_of(b.moving, {b.size});
  const NetOutput o = net.forward(rows, context, Gate::probability());
  const bool m2 = net.kind() == ModelKind::m2track_lite;
  Losses l;
  // The recentre: every pair (never gated).
  const torch::Tensor rec = smooth_l1_rows(o.recentre, recentre).mean();
  // The motion: moving targets only (as M2Track); yaw for m2track-lite only.
  torch::Tensor per = smooth_l1_rows(o.motion.narrow(1, 0, 2), motion.narrow(1, 0, 2));
  if (m2) per = per + c.yaw_weight * smooth_l1_rows(o.motion.narrow(1, 2, 1), motion.narrow(1, 2, 1));
  const torch::Tensor mot = (per * moving).sum() / moving.sum().clamp_min(1.0);
  // The gated path: the stage-1 box (and m2track-lite's final centre) under the moving
  // probability, so that the decision is trained where it acts.
  const torch::Tensor stage1 = stage1_box(o, Gate::probability());
  torch::Tensor box = smooth_l1_rows(stage1.narrow(1, 0, 2), final_xy);
  if (m2) {
    box = box + c.yaw_weight * smooth_l1_rows(stage1.narrow(1, 2, 1), motion.narrow(1, 2, 1)) +
          smooth_l1_rows(final_centre(o, Gate::probability()), final_xy);
  }
  const torch::Tensor box_mean = box.mean();
  const torch::Tensor state = F::binary_cross_entropy_with_logits(o.moving_logit, moving);
  l.total = rec + mot + box_mean + c.state_weight * state;
  if (m2) {
    const torch::Tensor seg_labels = torch::from_blob(b.seg.data(), {b.size * n2}, torch::kLong);
    const torch::Tensor valid = tensor_of(b.valid, {b.size * n2});
    const torch::Tensor ce =
        F::cross_entropy(o.seg_logits.reshape({b.size * n2, 2}), seg_labels, F::CrossEntropyFuncOptions().reduction(torch::kNone));
    const torch::Tensor seg = (ce * valid).sum() / valid.sum().clamp_min(1.0);
    l.total = l.total + c.seg_weight * seg;
    l.seg = seg.item<double>();
  }
  l.recentre = rec.item<double>();
  l.motion = mot.item<double>();
  l.box = box_mean.item<double>();
  l.state = state.item<double>();
  return l;
}

/// Cosine decay from lr at step 1 to lr_final at the last step.
double learning_rate(const TrainConfig& c, int step, int total) {
  if (total <= 1) return c.lr;
  const double t = static_cast<double>(step) / static_cast<double>(total - 1);
  return c.lr_final + 0.5 * (c.lr - c.lr_final) * (1.0 + std::cos(std::numbers::pi * t));
}

constexpr const char* kLogHeader = "step,epoch,loss,recentre_loss,motion_loss,box_loss,seg_loss,state_loss,lr\n";

std::string checkpoint_path(const TrainConfig& c) { return (std::filesystem::path(c.out) / "checkpoint.pt").string(); }

void write_checkpoint(const TrainConfig& c, LearnedNet& net, torch::optim::AdamW& optimizer, const WeightsInfo& info,
                      const nlohmann::json& config_json, int step, const std::string& log) {
  torch::serialize::OutputArchive archive;
  write_weights(archive, net, info);
  torch::serialize::OutputArchive opt;
  optimizer.save(opt);
  archive.write("train__optimizer", opt);
  archive.write("train__step", c10::IValue(static_cast<std::int64_t>(step)));
  archive.write("train__config", c10::IValue(config_json.dump()));
  archive.write("train__log", c10::IValue(log));
  std::ostringstream bytes;
  archive.save_to(bytes);
  write_file_atomically(checkpoint_path(c), bytes.str());
}

/// Restores net, optimiser, step and log from out/checkpoint.pt; its config must equal this one.
int read_checkpoint(const TrainConfig& c, std::shared_ptr<LearnedNet>& net, torch::optim::AdamW& optimizer,
                    const nlohmann::json& config_json, ModelKind kind, std::string& log) {
  const std::string path = checkpoint_path(c);
  const std::string bytes = read_file(path);
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(bytes.data(), bytes.size());
  } catch (const c10::Error&) {
    throw InputError(path, "", "not a torch checkpoint (unreadable or truncated)");
  }
  verify_zip_checksums(bytes, path);  // a damaged checkpoint must not resume (libtorch does not check)
  try {
    c10::IValue config, step, text;
    if (!archive.try_read("train__config", config) || !config.isString() || !archive.try_read("train__step", step) ||
        !step.isInt() || !archive.try_read("train__log", text) || !text.isString())
      throw InputError(path, "", "not a sotbench training checkpoint");
    const nlohmann::json saved = nlohmann::json::parse(config.toStringRef(), nullptr, false);
    if (saved != config_json) {
      std::string key;
      if (saved.is_object())
        for (const auto& [k, v] : config_json.items())
          if (!saved.contains(k) || saved[k] != v) { key = k; break; }
      throw InputError(path, key, "the checkpoint was written with another config" + (key.empty() ? std::string() : " (key '" + key + "' differs)") +
                                      "; resume with the same config or remove the folder");
    }
    const std::shared_ptr<LearnedNet> loaded = read_weights(archive, path, kind, nullptr);
    {
      torch::NoGradGuard no_grad;
      auto dst = net->named_parameters(true);
      for (const auto& p : loaded->named_parameters(true)) dst[p.key()].copy_(p.value());
    }
    torch::serialize::InputArchive opt;
    if (!archive.try_read("train__optimizer", opt)) throw InputError(path, "train__optimizer", "optimizer state missing");
    optimizer.load(opt);
    log = text.toStringRef();
    return static_cast<int>(step.toInt());
  } catch (const c10::Error& e) {
    throw InputError(path, "", std::string("corrupt checkpoint: ") + e.what_without_backtrace());
  }
}

std::vector<double> losses_of_log(const std::string& log) {
  std::vector<double> out;
  std::istringstream in(log);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const auto a = line.find(','), b = line.find(',', a + 1), e = line.find(',', b + 1);
    if (a == std::string::npos || b == std::string::npos) continue;
    out.push_back(std::stod(line.substr(b + 1, e - b - 1)));
  }
  return out;
}

}  // namespace

TrainResult module_side::train(const TrainConfig& c, const std::string& config_file, const TrainOptions& options) {
  using clock = std::chrono::steady_clock;
  const ModelKind kind = parse_model_kind(c.model, config_file, "model");
  const nlohmann::json config_json = train_config_schema().to_json(c);
  const std::filesystem::path out(c.out);
  std::error_code ec;
  if (std::filesystem::exists(out, ec) && !std::filesystem::is_directory(out, ec))
    throw InputError(config_file, "out", quote_for_error(c.out) + " exists and is not a folder");
  // A killed training's checkpoint.pt.tmp.PID, weights.pt.tmp.PID (and nothing else) go first.
  remove_dead_temporaries(c.out);
  // A new training writes into a new or empty folder only: a folder with anything in it (shipped
  // weights, another training, a user's files) is never overwritten.
  const bool has_checkpoint = std::filesystem::exists(out / "checkpoint.pt", ec);
  const bool empty = !std::filesystem::exists(out, ec) || std::filesystem::is_empty(out, ec);
  if (!options.resume && has_checkpoint)
    throw InputError(config_file, "out", quote_for_error(c.out) + " already holds a training (checkpoint.pt): pass --resume to continue it, or remove the folder");
  if (!options.resume && !empty)
    throw InputError(config_file, "out", quote_for_error(c.out) + " is not empty (a new training needs a new or empty folder; choose another out)");
  if (options.resume && !has_checkpoint && !empty)
    throw InputError(config_file, "out", "--resume: " + quote_for_error(c.out) + " holds no checkpoint.pt but is not empty (not a training's folder)");
  // --resume on a new or empty folder (a training killed before its first checkpoint) starts it.
  const bool resuming = options.resume && has_checkpoint;

  TrainResult result;
#if defined(__GLIBC__)
  // A training step allocates and frees tensors of many megabytes. By default glibc maps each
  // one afresh and unmaps it when freed, so every step paid the kernel for zeroed pages: on
  // m2track-lite a third of the training's CPU time was system time. Keeping freed memory in the
  // heap made the same steps 3.3x faster (150 steps: 162 -> 534 pairs/s); the numbers do not
  // change, only where the memory comes from.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 256 << 20);
#endif
  // The network, the optimiser and (with --resume) the checkpoint first: a bad checkpoint fails
  // before the data is loaded.
  set_torch_threads(c.threads);
  std::shared_ptr<LearnedNet> net = make_net(kind, c.seed);
  net->train();
  torch::optim::AdamW optimizer(net->parameters(),
                                torch::optim::AdamWOptions(c.lr).betas({c.beta1, 0.999}).weight_decay(c.weight_decay));
  WeightsInfo info;
  info.kind = kind;
  info.points = c.points;
  std::string log = kLogHeader;
  int step = 0;
  if (resuming) step = read_checkpoint(c, net, optimizer, config_json, kind, log);
  result.start_step = step;

  const auto t_load = clock::now();
  const nuscenes::Dataset dataset = nuscenes::Dataset::open(c.data.dataroot, c.data.version);
  const contracts::TrackletSet set = dataset.tracklets({c.data.split, {}, c.data.categories});
  std::vector<TrainingPair> pairs = make_pairs(set, c);
  if (pairs.empty())
    throw InputError(config_file, "data", "no training pairs: split " + quote_for_error(c.data.split) + " of " + quote_for_error(c.data.dataroot) +
                                              " has no tracklet with two frames (and enough target points)");
  load_points(dataset, set, pairs, c, kind, options);
  result.pairs = static_cast<long>(pairs.size());
  result.seconds_loading = std::chrono::duration<double>(clock::now() - t_load).count();

  const int n = static_cast<int>(pairs.size());
  const int per_epoch = (n + c.batch - 1) / c.batch;
  const int total = c.max_steps > 0 ? c.max_steps : c.epochs * per_epoch;
  const auto order_of = [&](int epoch) { return sample_indices(n, n, mix(mix(c.seed, 0x6f72646572), static_cast<std::uint64_t>(epoch))); };

  const auto t_train = clock::now();
  const std::clock_t cpu_train = std::clock();
  long pairs_done = 0;
  int order_epoch = -1;
  std::vector<int> order;
  while (step < total) {
    const int epoch = step / per_epoch, first = (step % per_epoch) * c.batch;
    if (epoch != order_epoch) order = order_of(order_epoch = epoch);
    Batch b = make_batch(pairs, order, first, std::min(c.batch, n - first), c, kind, epoch);
    const double lr = learning_rate(c, step, total);
    for (auto& group : optimizer.param_groups()) static_cast<torch::optim::AdamWOptions&>(group.options()).lr(lr);
    const Losses l = losses(*net, b, c);
    optimizer.zero_grad();
    l.total.backward();
    optimizer.step();
    ++step;
    pairs_done += b.size;
    const double loss = l.total.item<double>();
    if (!std::isfinite(loss))
      throw InputError(config_file, "lr", "the loss is not finite at step " + std::to_string(step) + " (lower lr?)");
    char line[256];
    std::snprintf(line, sizeof line, "%d,%d,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g\n", step, epoch, loss, l.recentre, l.motion, l.box, l.seg,
                  l.state, lr);
    log += line;
    const double secs = std::chrono::duration<double>(clock::now() - t_train).count();
    if (options.progress) options.progress({"training", step, total, epoch, loss, secs > 0 ? static_cast<double>(pairs_done) / secs : 0});
    if (step % c.checkpoint_every == 0 || step == total || step == options.stop_after_step) {
      write_checkpoint(c, *net, optimizer, info, config_json, step, log);
      write_file_atomically((out / "loss.csv").string(), log);
    }
    if (step == options.stop_after_step) break;
  }
  result.seconds_training = std::chrono::duration<double>(clock::now() - t_train).count();
  result.cpu_seconds_training = static_cast<double>(std::clock() - cpu_train) / CLOCKS_PER_SEC;
  result.pairs_per_second = result.seconds_training > 0 ? static_cast<double>(pairs_done) / result.seconds_training : 0;
  result.steps = step;
  result.losses = losses_of_log(log);

  info.about = {{"config", config_json}, {"steps", step}, {"pairs", result.pairs}};
  result.weights = (out / "weights.pt").string();
  // Written again at the end: a training killed between its last checkpoint and this file's
  // rewrite resumes with no step left to run, and must still end with the whole log.
  write_file_atomically((out / "loss.csv").string(), log);
  write_file_atomically((out / "config.json").string(), config_json.dump(2) + "\n");
  write_file_atomically((out / "loss.png").string(), loss_curve_png(result.losses, model_name(kind)));
  if (step < total) return result;  // stopped early (tests): no weights file
  net->eval();
  save_weights(result.weights, *net, info);

  // The probe: the trained network on epoch 0's first batch, on one thread (as the trackers run).
  set_torch_threads(1);
  Batch probe = make_batch(pairs, order_of(0), 0, std::min(c.batch, n), c, kind, 0);
  {
    c10::InferenceMode guard;
    const NetOutput o = net->forward(tensor_of(probe.rows, {probe.size, 2 * c.points, kPointChannels}),
                                     tensor_of(probe.context, {probe.size, kContextChannels}), Gate::decision());
    for (int i = 0; i < probe.size; ++i) {
      const Eigen::Vector4d m = compose_motion(model_output(o, i));
      for (int k = 0; k < 4; ++k) result.probe_motion.push_back(static_cast<float>(m[k]));
    }
  }
  result.probe_rows = std::move(probe.rows);
  result.probe_context = std::move(probe.context);
  result.probe_batch = probe.size;
  return result;
}

}  // namespace sot::training

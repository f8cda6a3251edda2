// Inference of the learned trackers (in the module, module_api.hpp): the weights cache, the
// tracker's steps, predict().
#include <map>
#include <mutex>

#include "src/core/error.hpp"
#include "src/trackers/learned/module_api.hpp"
#include "src/trackers/learned/nets.hpp"
#include "src/trackers/start_gate.hpp"

namespace sot::trackers::learned {

/// One learned tracker (learned.hpp says what it does).
class LearnedTracker : public Tracker {
 public:
  LearnedTracker(ModelKind kind, const LearnedParams& params);
  ~LearnedTracker() override;
  void init(const contracts::Frame& frame, const contracts::FirstBox& first) override;
  TrackOutput track(const contracts::Frame& frame, const Box& reference) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A network and what its weights file says of it (a member of LearnedTracker::Impl, so not in the
/// anonymous namespace).
struct LoadedNet {
  std::shared_ptr<LearnedNet> net;
  WeightsInfo info;
};

namespace {

std::mutex& cache_mutex() {
  static std::mutex m;
  return m;
}
std::map<std::string, LoadedNet>& cache() {
  static std::map<std::string, LoadedNet> c;
  return c;
}

/// The network of a weights file, loaded once per process (trackers are made per tracklet and run
/// on several threads; forward passes only read the parameters). "" = untrained of `seed`.
LoadedNet loaded_net(ModelKind kind, const std::string& weights, std::uint64_t seed) {
  const std::string key = model_name(kind) + "\n" + (weights.empty() ? "untrained:" + std::to_string(seed) : weights);
  const std::lock_guard lock(cache_mutex());
  if (const auto it = cache().find(key); it != cache().end()) return it->second;
  LoadedNet l;
  if (weights.empty()) {
    l.net = make_net(kind, seed);
    l.net->eval();
    l.info.kind = kind;
  } else {
    l.net = load_weights(weights, kind, &l.info);
  }
  cache().emplace(key, l);
  return l;
}

torch::Tensor as_tensor(const std::vector<float>& values, std::vector<std::int64_t> shape) {
  return torch::from_blob(const_cast<float*>(values.data()), shape, torch::kFloat);  // read only
}

}  // namespace

void module_side::clear_weights_cache() {
  const std::lock_guard lock(cache_mutex());
  cache().clear();
}

struct LearnedTracker::Impl {
  ModelKind kind;
  LearnedParams params;
  LoadedNet loaded;
  int points = 256;
  Token tracklet;
  std::string category;
  Eigen::Vector3d wlh = Eigen::Vector3d::Ones();
  Eigen::Matrix3Xd previous;  ///< the previous frame's points, global frame
  std::vector<contracts::PointSource> previous_source;
  bool was_moving = false;  ///< the network called the target moving in the last frame
  StartGate start;          ///< refuses a settled box's implausibly long first step
};

LearnedTracker::LearnedTracker(ModelKind kind, const LearnedParams& params) : impl_(std::make_unique<Impl>()) {
  impl_->kind = kind;
  impl_->params = params;
  impl_->loaded = loaded_net(kind, params.weights, params.seed);
  impl_->points = params.points > 0 ? params.points : impl_->loaded.info.points;
  set_torch_threads(1);
}

LearnedTracker::~LearnedTracker() = default;

void LearnedTracker::init(const contracts::Frame& frame, const contracts::FirstBox& first) {
  impl_->tracklet = first.tracklet;
  impl_->category = first.category;
  impl_->wlh = first.box.wlh;
  impl_->previous = frame.points.xyz;
  impl_->previous_source = frame.source;
  impl_->was_moving = false;
  impl_->start = StartGate{impl_->params.settle_frames, impl_->params.start_max_m};
  impl_->start.start(first.box.center);
}

TrackOutput LearnedTracker::track(const contracts::Frame& frame, const Box& reference) {
  Impl& s = *impl_;
  const SearchRegion region = search_region(s.kind, s.category, s.wlh);
  const LocalCloud prev_local = crop_to_box_frame(reference, s.previous, s.previous_source, region);
  const LocalCloud cur_local = crop_to_box_frame(reference, frame.points.xyz, frame.source, region);
  s.previous = frame.points.xyz;
  s.previous_source = frame.source;

  TrackOutput out;
  out.points_used = static_cast<int>(cur_local.size());
  const auto hold_still = [&] {
    s.was_moving = false;  // a frame the network did not call moving
    s.start.record(reference.center);
    out.box = reference;
    out.fallback = true;
    return out;
  };
  if (cur_local.size() < s.params.min_points) return hold_still();
  if (s.params.min_template_points > 0 &&
      count_points_in_box(reference_box_in_own_frame(s.wlh), prev_local.xyz) < s.params.min_template_points)
    return hold_still();

  std::vector<float> rows;
  rows.reserve(static_cast<std::size_t>(2 * s.points * kPointChannels));
  const std::uint64_t seed = frame_seed(s.params.seed, s.tracklet, frame.sample_token);
  append_frame_rows(rows, prev_local, s.points, true, s.wlh, seed);
  append_frame_rows(rows, cur_local, s.points, false, s.wlh, seed ^ 1u);
  const std::vector<float> context = pair_context(s.category, s.wlh);

  Eigen::Vector4d motion;
  {
    c10::InferenceMode guard;
    // Hysteresis: a target called moving in the frame before needs less evidence to stay moving
    // than a standing one needs to start.
    const Gate gate = Gate::decision(s.was_moving ? s.params.keep_moving_threshold : s.params.moving_threshold);
    const auto blas = blas_guard();
    const NetOutput o = s.loaded.net->forward(as_tensor(rows, {1, 2 * s.points, kPointChannels}), as_tensor(context, {1, kContextChannels}), gate);
    ModelOutput m = model_output(o, 0, gate);
    s.was_moving = m.moving;
    const double min_recentre = m.moving ? s.params.recentre_min_moving_m : s.params.recentre_min_m;
    if (m.recentre.norm() < min_recentre) m.recentre.setZero();
    if (m.refine.norm() < min_recentre) m.refine.setZero();
    motion = compose_motion(m);
  }
  if (!motion.allFinite()) return hold_still();
  out.box = apply_motion(reference, motion);
  if (!s.start.allows(out.box.center)) return hold_still();
  s.start.record(out.box.center);
  return out;
}

Prediction module_side::predict(ModelKind kind, const std::string& weights, std::uint64_t seed, const std::vector<float>& rows,
                   const std::vector<float>& context, int batch) {
  if (batch < 1 || context.size() != static_cast<std::size_t>(kContextChannels * batch) ||
      rows.size() % static_cast<std::size_t>(batch * 2 * kPointChannels) != 0)
    throw std::invalid_argument("predict: rows / context sizes do not match the batch");
  const auto n2 = static_cast<std::int64_t>(rows.size() / static_cast<std::size_t>(batch * kPointChannels));
  const LoadedNet l = loaded_net(kind, weights, seed);
  set_torch_threads(1);
  c10::InferenceMode guard;
  const auto blas = blas_guard();
  const NetOutput o = l.net->forward(as_tensor(rows, {batch, n2, kPointChannels}), as_tensor(context, {batch, kContextChannels}), Gate::decision());
  const auto copy = [](const torch::Tensor& t) {
    const torch::Tensor c = t.contiguous();
    return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
  };
  Prediction p;
  for (int i = 0; i < batch; ++i) {
    const Eigen::Vector4d m = compose_motion(model_output(o, i));
    for (int k = 0; k < 4; ++k) p.motion.push_back(static_cast<float>(m[k]));
  }
  if (o.seg_logits.defined()) p.target_probability = copy(torch::softmax(o.seg_logits, 2).select(2, 1));
  p.moving_probability = copy(torch::sigmoid(o.moving_logit));
  return p;
}

std::unique_ptr<Tracker> module_side::make_tracker(ModelKind kind, const LearnedParams& params) {
  return std::make_unique<LearnedTracker>(kind, params);
}

}  // namespace sot::trackers::learned

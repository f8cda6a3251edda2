#include "src/trackers/learned/nets.hpp"

#include <dlfcn.h>

#include <mutex>

#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/core/error_text.hpp"
#include "src/core/zip_checksums.hpp"

namespace sot::trackers::learned {
namespace {

namespace nn = torch::nn;

/// A PointNet shared MLP: Linear + ReLU per step, applied to the last axis of [B, P, C].
nn::Sequential shared_mlp(const std::vector<std::int64_t>& channels) {
  nn::Sequential s;
  for (std::size_t i = 0; i + 1 < channels.size(); ++i) {
    s->push_back(nn::Linear(channels[i], channels[i + 1]));
    s->push_back(nn::ReLU());
  }
  return s;
}

/// Max over the points (axis 1) of features already zeroed at padding rows (they are >= 0 after ReLU).
torch::Tensor max_pool(const torch::Tensor& features) { return std::get<0>(features.max(1)); }

/// Weighted centroid of xyz [B, P, 3] with weights w [B, P, 1] (0 when the weights sum to 0).
torch::Tensor centroid(const torch::Tensor& xyz, const torch::Tensor& w) {
  return (xyz * w).sum(1) / w.sum(1).clamp_min(1e-3);
}

/// p2p-lite: P2P-point's idea. One shared MLP (7 -> 16 -> 32 -> 64 -> 128, the paper's backbone
/// channels, tables.json "training") over the rows of both frames; max-pooled features per frame
/// (previous, current, their difference), each frame's centroid and the context go to a head
/// giving the recentre (x, y), the motion (x, y; P2P's nuScenes configs never rotate the box) and
/// the moving logit.
class P2PLiteNet final : public LearnedNet {
 public:
  P2PLiteNet() {
    backbone_ = register_module("backbone", shared_mlp({kPointChannels, 16, 32, 64, 128}));
    head_ = register_module("head", nn::Sequential(nn::Linear(3 * 128 + 3 + 3 + kContextChannels, 256), nn::ReLU(),
                                                   nn::Linear(256, 128), nn::ReLU(), nn::Linear(128, 5)));
  }
  ModelKind kind() const override { return ModelKind::p2p_lite; }

  NetOutput forward(const torch::Tensor& rows, const torch::Tensor& context, Gate) override {
    const std::int64_t n = rows.size(1) / 2;
    const torch::Tensor valid = rows.narrow(2, 4, 1);
    const torch::Tensor xyz = rows.narrow(2, 0, 3);
    const torch::Tensor f = backbone_->forward(rows) * valid;
    const torch::Tensor prev = max_pool(f.narrow(1, 0, n)), cur = max_pool(f.narrow(1, n, n));
    const torch::Tensor c_prev = centroid(xyz.narrow(1, 0, n), valid.narrow(1, 0, n));
    const torch::Tensor c_cur = centroid(xyz.narrow(1, n, n), valid.narrow(1, n, n));
    const torch::Tensor h = head_->forward(torch::cat({prev, cur, cur - prev, c_prev, c_cur, context}, 1));
    NetOutput out;
    out.recentre = h.narrow(1, 0, 2);
    out.motion = torch::cat({h.narrow(1, 2, 2), torch::zeros_like(h.narrow(1, 0, 1))}, 1);
    out.moving_logit = h.select(1, 4);
    return out;
  }

 private:
  nn::Sequential backbone_{nullptr}, head_{nullptr};
};

/// m2track-lite: M2Track's motion-centric idea in two stages.
/// Stage 1: per-row features of the merged two-frame cloud (7 -> 16 -> 32 -> 64, the previous
/// frame's rows carrying the targetness mask of the reference box) with the cloud's pooled feature
/// give a target / background segmentation; features weighted by the target probability and
/// pooled per frame (with their difference and each frame's target-weighted centroid) and the
/// context give three heads: the previous box in the reference frame
/// (recentre, ungated), the previous-to-current motion (x, y, yaw) and the moving logit.
/// Stage 2: the current frame's points in the stage-1 box frame, weighted by their target
/// probability, give a correction (x, y) of that box's centre.
class M2TrackLiteNet final : public LearnedNet {
 public:
  M2TrackLiteNet() {
    point_ = register_module("point", shared_mlp({kPointChannels, 16, 32, 64}));
    seg_ = register_module("seg", nn::Sequential(nn::Linear(128, 64), nn::ReLU(), nn::Linear(64, 2)));
    motion_feat_ = register_module("motion_feat", shared_mlp({64 + kPointChannels, 128}));
    const std::int64_t z = 3 * 128 + 3 + 3 + kContextChannels;
    recentre_head_ = register_module("recentre_head", nn::Sequential(nn::Linear(z, 128), nn::ReLU(), nn::Linear(128, 2)));
    motion_head_ = register_module("motion_head", nn::Sequential(nn::Linear(z, 128), nn::ReLU(), nn::Linear(128, 3)));
    state_head_ = register_module("state_head", nn::Sequential(nn::Linear(z, 64), nn::ReLU(), nn::Linear(64, 1)));
    refine_feat_ = register_module("refine_feat", shared_mlp({4, 32, 64, 128}));
    refine_head_ = register_module("refine_head", nn::Sequential(nn::Linear(128 + 3 + kContextChannels, 128), nn::ReLU(), nn::Linear(128, 2)));
  }
  ModelKind kind() const override { return ModelKind::m2track_lite; }

  NetOutput forward(const torch::Tensor& rows, const torch::Tensor& context, Gate gate) override {
    const std::int64_t n = rows.size(1) / 2;
    const torch::Tensor valid = rows.narrow(2, 4, 1);
    NetOutput out;
    // Stage 1: segmentation, then recentre, motion and state.
    const torch::Tensor f = point_->forward(rows) * valid;
    const torch::Tensor g = max_pool(f).unsqueeze(1).expand_as(f);
    out.seg_logits = seg_->forward(torch::cat({f, g}, 2));
    const torch::Tensor p = torch::softmax(out.seg_logits, 2).narrow(2, 1, 1) * valid;
    const torch::Tensor h = motion_feat_->forward(torch::cat({rows, f}, 2)) * p;
    // Per frame: the pooled target features, their difference and the target-weighted centroid
    // (where the segmented object is in each frame: the plainest evidence of its motion).
    const torch::Tensor xyz = rows.narrow(2, 0, 3);
    const torch::Tensor h_prev = max_pool(h.narrow(1, 0, n)), h_cur = max_pool(h.narrow(1, n, n));
    const torch::Tensor z = torch::cat({h_prev, h_cur, h_cur - h_prev, centroid(xyz.narrow(1, 0, n), p.narrow(1, 0, n)),
                                        centroid(xyz.narrow(1, n, n), p.narrow(1, n, n)), context},
                                       1);
    out.recentre = recentre_head_->forward(z);
    out.motion = motion_head_->forward(z);
    out.moving_logit = state_head_->forward(z).squeeze(1);
    // Stage 2: the current points in the stage-1 box frame (detached: the correction learns from
    // where stage 1 puts the box).
    const torch::Tensor box = stage1_box(out, gate).detach();
    const torch::Tensor q = rows.narrow(1, n, n).narrow(2, 0, 2) - box.narrow(1, 0, 2).unsqueeze(1);
    const torch::Tensor c = torch::cos(box.narrow(1, 2, 1)).unsqueeze(1), s = torch::sin(box.narrow(1, 2, 1)).unsqueeze(1);
    const torch::Tensor qx = q.narrow(2, 0, 1), qy = q.narrow(2, 1, 1);
    const torch::Tensor local = torch::cat({c * qx + s * qy, -s * qx + c * qy, rows.narrow(1, n, n).narrow(2, 2, 1)}, 2);
    const torch::Tensor pc = p.narrow(1, n, n);
    const torch::Tensor r = max_pool(refine_feat_->forward(torch::cat({local, pc}, 2)) * pc);
    out.refine = refine_head_->forward(torch::cat({r, centroid(local, pc), context}, 1));
    return out;
  }

 private:
  nn::Sequential point_{nullptr}, seg_{nullptr}, motion_feat_{nullptr}, recentre_head_{nullptr}, motion_head_{nullptr},
      state_head_{nullptr}, refine_feat_{nullptr}, refine_head_{nullptr};
};

constexpr std::int64_t kFormat = 2;

/// Archive keys cannot hold '.', so "backbone.0.weight" is stored as "model/backbone/0/weight"
/// with '/' replaced by "__".
std::string archive_key(const std::string& name) {
  std::string k = "model__";
  for (const char ch : name) k += ch == '.' ? std::string("__") : std::string(1, ch);
  return k;
}

}  // namespace

torch::Tensor moving_gate(const NetOutput& o, Gate gate) {
  const torch::Tensor p = torch::sigmoid(o.moving_logit).unsqueeze(1);
  return gate.soft ? p : (p > gate.threshold).to(torch::kFloat);
}

torch::Tensor stage1_box(const NetOutput& o, Gate gate) {
  const torch::Tensor g = moving_gate(o, gate);
  return torch::cat({o.recentre + g * o.motion.narrow(1, 0, 2), g * o.motion.narrow(1, 2, 1)}, 1);
}

torch::Tensor final_centre(const NetOutput& o, Gate gate) {
  const torch::Tensor box = stage1_box(o, gate);
  if (!o.refine.defined()) return box.narrow(1, 0, 2);
  const torch::Tensor c = torch::cos(box.narrow(1, 2, 1)), s = torch::sin(box.narrow(1, 2, 1));
  const torch::Tensor rx = o.refine.narrow(1, 0, 1), ry = o.refine.narrow(1, 1, 1);
  return box.narrow(1, 0, 2) + torch::cat({c * rx - s * ry, s * rx + c * ry}, 1);
}

ModelOutput model_output(const NetOutput& o, std::int64_t i, Gate gate) {
  const auto at = [i](const torch::Tensor& t, std::int64_t k) { return static_cast<double>(t[i][k].item<float>()); };
  ModelOutput m;
  m.recentre = {at(o.recentre, 0), at(o.recentre, 1)};
  m.motion = {at(o.motion, 0), at(o.motion, 1), at(o.motion, 2)};
  m.moving = moving_gate(o, gate)[i][0].item<float>() > 0.5f;  // the decision stage 2 was given
  if (o.refine.defined()) m.refine = {at(o.refine, 0), at(o.refine, 1)};
  return m;
}

std::shared_ptr<LearnedNet> make_net(ModelKind kind, std::uint64_t seed) {
  torch::manual_seed(seed);
  std::shared_ptr<LearnedNet> net;
  if (kind == ModelKind::p2p_lite) net = std::make_shared<P2PLiteNet>();
  else net = std::make_shared<M2TrackLiteNet>();
  return net;
}

void write_weights(torch::serialize::OutputArchive& archive, LearnedNet& net, const WeightsInfo& info) {
  archive.write("sotbench__format", c10::IValue(kFormat));
  archive.write("sotbench__model", c10::IValue(model_name(info.kind)));
  archive.write("sotbench__points", c10::IValue(static_cast<std::int64_t>(info.points)));
  archive.write("sotbench__about", c10::IValue(info.about.dump()));
  for (const auto& p : net.named_parameters(true)) archive.write(archive_key(p.key()), p.value().detach());
}

void save_weights(const std::string& path, LearnedNet& net, const WeightsInfo& info) {
  torch::serialize::OutputArchive archive;
  write_weights(archive, net, info);
  std::ostringstream bytes;
  archive.save_to(bytes);
  write_file_atomically(path, bytes.str());
}

std::shared_ptr<LearnedNet> read_weights(torch::serialize::InputArchive& archive, const std::string& file,
                                         ModelKind expected, WeightsInfo* info) {
  const auto read_value = [&](const std::string& key) {
    c10::IValue v;
    if (!archive.try_read(key, v)) throw InputError(file, key, "not a sotbench weights file (missing '" + key + "')");
    return v;
  };
  const c10::IValue format = read_value("sotbench__format");
  if (!format.isInt() || format.toInt() != kFormat)
    throw InputError(file, "sotbench__format", "unsupported weights format (expected " + std::to_string(kFormat) +
                                                   "; format 1 is the networks before the recentre / motion split: retrain)");
  const c10::IValue model = read_value("sotbench__model");
  if (!model.isString() || model.toStringRef() != model_name(expected))
    throw InputError(file, "sotbench__model",
                     "weights of " + (model.isString() ? quote_for_error(model.toStringRef()) : std::string("an unknown model")) +
                         ", expected '" + model_name(expected) + "'");
  const c10::IValue points = read_value("sotbench__points");
  if (!points.isInt() || points.toInt() < 1 || points.toInt() > 65536)
    throw InputError(file, "sotbench__points", "points per frame must be an integer 1..65536");
  const c10::IValue about = read_value("sotbench__about");
  WeightsInfo w;
  w.kind = expected;
  w.points = static_cast<int>(points.toInt());
  if (about.isString()) w.about = nlohmann::json::parse(about.toStringRef(), nullptr, false);
  if (w.about.is_discarded()) w.about = nullptr;

  std::shared_ptr<LearnedNet> net = make_net(expected, 0);
  torch::NoGradGuard no_grad;
  for (auto& p : net->named_parameters(true)) {
    torch::Tensor t;
    if (!archive.try_read(archive_key(p.key()), t)) throw InputError(file, p.key(), "tensor missing");
    if (t.sizes() != p.value().sizes() || t.scalar_type() != torch::kFloat)
      throw InputError(file, p.key(), "tensor of shape " + c10::str(t.sizes()) + " (" + std::string(c10::toString(t.scalar_type())) +
                                          "), expected " + c10::str(p.value().sizes()) +
                                          " (Float): weights of another version of the network, or not written by sotbench train; "
                                          "retrain with sotbench train");
    if (!torch::isfinite(t).all().item<bool>()) throw InputError(file, p.key(), "tensor holds values that are not finite");
    p.value().copy_(t);
  }
  net->eval();
  if (info) *info = std::move(w);
  return net;
}

std::shared_ptr<LearnedNet> load_weights(const std::string& path, ModelKind expected, WeightsInfo* info) {
  const std::string bytes = read_file(path);  // InputError naming the file: missing, directory, unreadable
  if (bytes.empty()) throw InputError(path, "", "empty weights file");
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(bytes.data(), bytes.size());
  } catch (const c10::Error&) {
    throw InputError(path, "", "not a torch weights archive (unreadable or truncated)");
  }
  verify_zip_checksums(bytes, path);  // libtorch's reader does not compare the entries' CRC-32
  try {
    return read_weights(archive, path, expected, info);
  } catch (const c10::Error& e) {
    throw InputError(path, "", std::string("corrupt weights archive: ") + e.what_without_backtrace());
  }
}

namespace {

// What the BLAS under libtorch allows. OpenBLAS is asked for one thread per call: the runner
// already runs one tracklet per thread. Its serial build (`openblas_get_parallel() == 0`) shares
// buffers between callers, so concurrent calls give different results run after run; its threaded
// builds and other BLAS libraries take concurrent callers. Whether forward passes must take turns
// is found once, on the first call, which also asks OpenBLAS for one thread per call.
bool blas_serialises_calls() {
  static const bool serial = [] {
    void* h = ::dlopen("libopenblas.so.0", RTLD_NOW | RTLD_NOLOAD);  // only if already loaded
    if (h == nullptr) return false;
    if (auto set = reinterpret_cast<void (*)(int)>(::dlsym(h, "openblas_set_num_threads"))) set(1);
    const auto parallel = reinterpret_cast<int (*)()>(::dlsym(h, "openblas_get_parallel"));
    const bool serial_build = parallel != nullptr && parallel() == 0;
    ::dlclose(h);  // drops the reference taken above; the library stays loaded
    return serial_build;
  }();
  return serial;
}

}  // namespace

void set_torch_threads(int threads) {
  static std::mutex mutex;
  const std::lock_guard lock(mutex);
  (void)blas_serialises_calls();
  if (torch::get_num_threads() != threads) torch::set_num_threads(threads);
}

std::unique_lock<std::mutex> blas_guard() {
  static std::mutex mutex;
  return blas_serialises_calls() ? std::unique_lock(mutex) : std::unique_lock<std::mutex>();
}

}  // namespace sot::trackers::learned

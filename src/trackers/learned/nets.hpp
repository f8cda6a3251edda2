#pragma once
// The two networks (torch::nn modules, CPU, float32) and their weights files. Internal header:
// it includes torch, so only nets.cpp, inference.cpp and train.cpp include it (the public headers
// learned.hpp and train.hpp do not).
//
// Both take the pair rows of pair_input.hpp, [B, 2N, kPointChannels], and the pair context
// [B, kContextChannels] (box size, category one-hot), and give the parts of pair_input.hpp's
// ModelOutput as tensors; the gate (moving or not) is applied by whoever composes them.
#include <memory>
#include <mutex>
#include <string>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "src/trackers/learned/pair_input.hpp"

namespace sot::trackers::learned {

struct NetOutput {
  torch::Tensor recentre;      ///< [B, 2] the previous frame's object in the reference box frame (x, y)
  torch::Tensor motion;        ///< [B, 3] its motion to the current frame (x, y, yaw); p2p-lite's yaw is 0
  torch::Tensor moving_logit;  ///< [B] > 0: moving
  torch::Tensor refine;        ///< [B, 2] m2track-lite: stage 2's correction in the stage-1 box frame (undefined for p2p-lite)
  torch::Tensor seg_logits;    ///< [B, 2N, 2] m2track-lite: background / target per row (undefined for p2p-lite)
};

/// How the moving decision enters m2track-lite's second stage (which works in the first-stage
/// box): training uses the moving probability (soft), test time the decision (hard, as M2Track:
/// moving when the probability is above `threshold`).
struct Gate {
  bool soft = false;
  double threshold = 0.5;
  static Gate probability() { return {true, 0.5}; }
  static Gate decision(double threshold = 0.5) { return {false, threshold}; }
};

class LearnedNet : public torch::nn::Module {
 public:
  virtual NetOutput forward(const torch::Tensor& rows, const torch::Tensor& context, Gate gate) = 0;
  virtual ModelKind kind() const = 0;
};

/// The stage-1 box (x, y, yaw in the reference frame, [B, 3]) of an output under `gate`:
/// recentre + g * motion, yaw g * motion yaw, g the moving probability (soft) or decision (hard).
torch::Tensor stage1_box(const NetOutput& o, Gate gate);
/// The final centre (x, y, [B, 2]): the stage-1 box plus its frame's `refine` (when defined).
torch::Tensor final_centre(const NetOutput& o, Gate gate);

/// The moving gate [B, 1]: the moving probability (soft) or the decision, 1 when it is above the
/// threshold (hard). stage1_box and model_output both use it, so they never disagree.
torch::Tensor moving_gate(const NetOutput& o, Gate gate);
/// Pair `i` of a batch's output as the tracker uses it, moving as `gate` (a decision) decides.
ModelOutput model_output(const NetOutput& o, std::int64_t i, Gate gate = Gate::decision());

/// A new network with initial weights drawn from `seed` (torch's generator, seeded here).
std::shared_ptr<LearnedNet> make_net(ModelKind kind, std::uint64_t seed);

/// Everything a weights file holds besides the tensors.
struct WeightsInfo {
  ModelKind kind = ModelKind::p2p_lite;
  int points = 256;        ///< points per frame the model was trained with
  nlohmann::json about;    ///< the training config and its last step (free form)
};

/// The weights file format (README.md here): a torch archive (zip) with the module's parameters
/// under their names, plus "sotbench.format" (2; 1 was the networks before the recentre / motion
/// split), "sotbench.model", "sotbench.points" and
/// "sotbench.about" (JSON text). Written atomically.
void save_weights(const std::string& path, LearnedNet& net, const WeightsInfo& info);
/// Serialises into an archive (for checkpoints, which add the optimiser state).
void write_weights(torch::serialize::OutputArchive& archive, LearnedNet& net, const WeightsInfo& info);
/// Reads a weights file: InputError naming the file when it is missing, a directory, not a torch
/// archive, of another model or format, or when a tensor is missing or has the wrong shape.
std::shared_ptr<LearnedNet> load_weights(const std::string& path, ModelKind expected, WeightsInfo* info = nullptr);
/// The same from an archive already opened; `file` names it in errors.
std::shared_ptr<LearnedNet> read_weights(torch::serialize::InputArchive& archive, const std::string& file,
                                         ModelKind expected, WeightsInfo* info);

/// Torch's intra-op threads: set once per process before the first forward (results depend on
/// the thread count only through torch; the trackers use 1).
void set_torch_threads(int threads);

/// Held around a forward pass that may run beside others: locked when the BLAS under libtorch is
/// the serial OpenBLAS, which is not safe for concurrent calls; empty otherwise.
[[nodiscard]] std::unique_lock<std::mutex> blas_guard();

}  // namespace sot::trackers::learned

#pragma once
// The two networks (torch::nn modules, CPU, float32) and their weights files. Internal header:
// it includes torch, so only nets.cpp, inference.cpp and train.cpp include it (the public headers
// learned.hpp and train.hpp do not).
//
// Both take the pair rows of pair_input.hpp, [B, 2N, 5] (x, y, z, t, valid), and the box size
// [B, 3] (w, l, h), and give the motion (dx, dy, dz, dyaw) of the target from the reference box,
// in the reference box frame.
#include <memory>
#include <string>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "src/trackers/learned/pair_input.hpp"

namespace sot::trackers::learned {

struct NetOutput {
  torch::Tensor motion;        ///< [B, 4] final motion (m2track-lite: after the refinement stage)
  torch::Tensor coarse;        ///< [B, 4] m2track-lite: the first-stage motion (p2p-lite: = motion)
  torch::Tensor seg_logits;    ///< [B, 2N, 2] m2track-lite: background / target per row (undefined for p2p-lite)
  torch::Tensor state_logits;  ///< [B, 2] m2track-lite: static / moving (undefined for p2p-lite)
};

class LearnedNet : public torch::nn::Module {
 public:
  /// `zero_static`: m2track-lite replaces the first-stage motion by zero when the state head says
  /// static (test time, as M2Track); training keeps the regressed motion.
  virtual NetOutput forward(const torch::Tensor& rows, const torch::Tensor& wlh, bool zero_static) = 0;
  virtual ModelKind kind() const = 0;
};

/// A new network with initial weights drawn from `seed` (torch's generator, seeded here).
std::shared_ptr<LearnedNet> make_net(ModelKind kind, std::uint64_t seed);

/// Everything a weights file holds besides the tensors.
struct WeightsInfo {
  ModelKind kind = ModelKind::p2p_lite;
  int points = 256;        ///< points per frame the model was trained with
  nlohmann::json about;    ///< the training config and its last step (free form)
};

/// The weights file format (README.md here): a torch archive (zip) with the module's parameters
/// under their names, plus "sotbench.format" (1), "sotbench.model", "sotbench.points" and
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

}  // namespace sot::trackers::learned

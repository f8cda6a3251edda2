#pragma once
// The floor rows of a report: predictions made from the ground truth alone, so a reader sees what
// each tracker adds beyond standing still. They are scored like any run (same matching,
// same accumulate) and shown apart from the runs (italic labels, never marked best).
//   floor: first box kept   every frame = the tracklet's first GT box (what `kalman` with prior
//                            speed 0 does in the protocol mode: its own result is its reference)
//   oracle: constant velocity of GT boxes 0 and 1
//                            frame k = box 0 + s_k (box 1 - box 0) in x, y, z and yaw (wrapped),
//                            size of box 0; s_k = (t_k - t_0) / (t_1 - t_0) when the frames carry
//                            increasing timestamps, else k. An oracle: it uses the second GT box.
#include <cstddef>
#include <string>
#include <vector>

#include "eval/ground_truth.hpp"
#include "src/contracts/records.hpp"

namespace sot::eval {

enum class FloorKind { first_box, constant_velocity_oracle };

struct Floor {
  FloorKind kind;
  const char* label;  ///< the row label (the run's tracker name; no variant)
};

/// The floor rows in report order.
const std::vector<Floor>& floors();
/// True when `tracker` (with an empty variant) is one of the floor labels.
bool is_floor_label(const std::string& tracker);

/// The floor's box for frame k of a tracklet (k < frames.size()).
Box floor_box(FloorKind kind, const GtTracklet& tracklet, std::size_t k);

/// One record per floor and GT frame (runs = floors(), in order); `file` names the set.
contracts::TrackRecordSet floor_predictions(const GroundTruth& gt);

}  // namespace sot::eval

#include "eval/ground_truth.hpp"

#include <algorithm>

#include "eval/overlap.hpp"
#include "src/core/error.hpp"

namespace sot::eval {

GroundTruthIndex::GroundTruthIndex(const GroundTruth& gt) : gt_(&gt) {
  std::size_t total = 0;
  for (const auto& t : gt.tracklets) total += t.frames.size();
  frame_tracklet_.reserve(total);
  frame_in_tracklet_.reserve(total);
  frame_by_tokens_.reserve(total);
  for (int ti = 0; ti < static_cast<int>(gt.tracklets.size()); ++ti) {
    const GtTracklet& t = gt.tracklets[ti];
    const std::string where = "tracklet " + t.token.str();
    const auto cat = std::find(gt.categories.begin(), gt.categories.end(), t.category);
    if (cat == gt.categories.end())
      throw InputError("ground truth", where, "category '" + t.category + "' is not among the evaluated categories");
    if (t.frames.empty()) throw InputError("ground truth", where, "tracklet has no frames");
    if (!tracklet_by_token_.emplace(t.token, ti).second)
      throw InputError("ground truth", where, "tracklet token appears twice");
    tracklet_category_.push_back(static_cast<int>(cat - gt.categories.begin()));
    offsets_.push_back(frame_tracklet_.size());
    for (int fi = 0; fi < static_cast<int>(t.frames.size()); ++fi) {
      const long flat = static_cast<long>(frame_tracklet_.size());
      frame_tracklet_.push_back(ti);
      frame_in_tracklet_.push_back(fi);
      check_box(t.frames[fi].box, "ground truth", describe_frame(static_cast<std::size_t>(flat)), "ground-truth");
      if (!frame_by_tokens_.emplace(std::pair{t.token, t.frames[fi].sample_token}, flat).second)
        throw InputError("ground truth", describe_frame(static_cast<std::size_t>(flat)), "sample appears twice in the tracklet");
    }
  }
}

int GroundTruthIndex::find_tracklet(const Token& tracklet) const {
  const auto it = tracklet_by_token_.find(tracklet);
  return it == tracklet_by_token_.end() ? -1 : it->second;
}

long GroundTruthIndex::find_frame(const Token& tracklet, const Token& sample) const {
  const auto it = frame_by_tokens_.find({tracklet, sample});
  return it == frame_by_tokens_.end() ? -1 : it->second;
}

std::string GroundTruthIndex::describe_frame(std::size_t frame) const {
  const GtTracklet& t = gt_->tracklets[frame_tracklet_[frame]];
  const int fi = frame_in_tracklet_[frame];
  return "tracklet " + t.token.str() + " frame " + std::to_string(fi) + " (sample " + t.frames[fi].sample_token.str() + ")";
}

}  // namespace sot::eval

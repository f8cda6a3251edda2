#include "eval/tracklet_adapter.hpp"

namespace sot::eval {

GroundTruth ground_truth_from(const contracts::TrackletSet& set, const std::vector<std::string>& categories,
                              std::vector<std::string> protocol_lines) {
  GroundTruth gt;
  gt.categories = categories;
  gt.protocol_lines = std::move(protocol_lines);
  gt.tracklets.reserve(set.tracklets.size());
  for (const contracts::Tracklet& t : set.tracklets) gt.tracklets.push_back(gt_tracklet_of(t));
  return gt;
}

GtTracklet gt_tracklet_of(const contracts::Tracklet& t) {
  GtTracklet out;
  out.token = t.instance_token;
  out.category = t.category;
  out.scene = t.scene_name;
  out.initial_range = t.frames.empty() ? 0.0 : t.frames.front().ego_distance;
  out.frames.reserve(t.frames.size());
  for (const contracts::TrackletFrame& f : t.frames) out.frames.push_back({f.sample_token, f.gt_box, f.num_lidar_pts, f.timestamp});
  return out;
}

}  // namespace sot::eval

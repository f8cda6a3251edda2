#include "eval/breakdowns.hpp"

#include <cstdio>

#include "eval/drift.hpp"
#include "eval/evaluate.hpp"

namespace sot::eval {

namespace {
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}
}  // namespace

std::vector<std::string> range_bucket_labels(const std::vector<double>& edges) {
  std::vector<std::string> out;
  if (edges.empty()) return {"all"};
  out.push_back("< " + num(edges.front()) + " m");
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) out.push_back(num(edges[i]) + "-" + num(edges[i + 1]) + " m");
  out.push_back(">= " + num(edges.back()) + " m");
  return out;
}

int range_bucket(double range, const std::vector<double>& edges) {
  int b = 0;
  for (double e : edges) b += range >= e;
  return b;
}

std::vector<std::string> density_bucket_labels(const std::vector<int>& edges) {
  if (edges.empty()) return {"all"};
  std::vector<std::string> out{"< " + std::to_string(edges[0]) + " pts"};
  if (edges.size() >= 2) {
    out.push_back(std::to_string(edges[0]) + "-" + std::to_string(edges[1]) + " pts");
    for (std::size_t i = 1; i + 1 < edges.size(); ++i)
      out.push_back(std::to_string(edges[i] + 1) + "-" + std::to_string(edges[i + 1]) + " pts");
    out.push_back("> " + std::to_string(edges.back()) + " pts");
  } else {
    out.push_back(">= " + std::to_string(edges[0]) + " pts");
  }
  return out;
}

std::vector<std::string> motion_bucket_labels(double threshold_m) {
  return {"static (< " + num(threshold_m) + " m)", "moving"};
}

int density_bucket(int points, const std::vector<int>& edges) {
  if (edges.empty()) return 0;
  if (points < edges[0]) return 0;
  int b = 1;
  for (std::size_t i = 1; i < edges.size(); ++i) b += points > edges[i];
  return b;
}

namespace {

std::vector<std::string> range_labels(const EvalConfig& c) {
  return c.breakdowns.range_edges.empty() ? std::vector<std::string>{} : range_bucket_labels(c.breakdowns.range_edges);
}
std::vector<std::string> density_labels(const EvalConfig& c) {
  return c.breakdowns.density_edges.empty() ? std::vector<std::string>{} : density_bucket_labels(c.breakdowns.density_edges);
}

// Initial range (paper Table IV): the range of the tracklet's first box from the ego vehicle.
int initial_range_bucket(const FrameContext& f, const EvalConfig& c) { return range_bucket(f.tracklet.initial_range, c.breakdowns.range_edges); }

// Point density of the frame's GT box: raw LiDAR points (the annotation's num_lidar_pts).
int gt_points_bucket(const FrameContext& f, const EvalConfig& c) { return density_bucket(f.gt.num_points, c.breakdowns.density_edges); }

// The same with virtual cues, as the record gives it; frames without the count are left out.
int gt_points_with_cues_bucket(const FrameContext& f, const EvalConfig& c) {
  if (!f.record || f.record->num_points_with_cues < 0) return -1;
  return density_bucket(f.record->num_points_with_cues, c.breakdowns.density_edges);
}
bool gives_cue_points(const RunSummary& run) { return run.cue_point_frames > 0; }

// The tracklet's motion (eval/drift.hpp): static when every GT centre stays near the first.
std::vector<std::string> motion_labels(const EvalConfig& c) { return motion_bucket_labels(c.breakdowns.static_threshold_m); }
int motion_bucket(const FrameContext& f, const EvalConfig&) { return f.static_tracklet ? kStatic : kMoving; }

}  // namespace

const std::vector<Breakdown>& breakdowns() {
  static const std::vector<Breakdown> list = {
      {"range", "By initial range of the tracklet (first box from the ego vehicle)", "Initial range", range_labels,
       initial_range_bucket, nullptr, PaperTable::by_initial_range},
      {"density", "By LiDAR points in the frame's ground-truth box", "GT box points", density_labels, gt_points_bucket,
       nullptr, PaperTable::none},
      {"density_cues",
       "By points in the frame's ground-truth box, raw plus virtual cues (frames whose record gives num_points_with_cues)",
       "GT box points with cues", density_labels, gt_points_with_cues_bucket, gives_cue_points, PaperTable::none},
      {"motion", "By the tracklet's motion (static: every GT centre within the threshold of the first, bird's-eye)",
       "Motion", motion_labels, motion_bucket, nullptr, PaperTable::none},
  };
  return list;
}

}  // namespace sot::eval

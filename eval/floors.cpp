#include "eval/floors.hpp"

#include <cmath>
#include <numbers>

namespace sot::eval {

const std::vector<Floor>& floors() {
  static const std::vector<Floor> list = {
      {FloorKind::first_box, "floor: first box kept"},
      {FloorKind::constant_velocity_oracle, "oracle: constant velocity of GT boxes 0 and 1"},
  };
  return list;
}

bool is_floor_label(const std::string& tracker) {
  for (const Floor& f : floors())
    if (tracker == f.label) return true;
  return false;
}

namespace {

// Progress of frame k along the step from box 0 to box 1: by time when every timestamp is given
// and the first two increase, else by frame index.
double step_fraction(const GtTracklet& t, std::size_t k) {
  const std::int64_t t0 = t.frames[0].timestamp_us, t1 = t.frames[1].timestamp_us, tk = t.frames[k].timestamp_us;
  if (t0 > 0 && t1 > t0 && tk > 0) return static_cast<double>(tk - t0) / static_cast<double>(t1 - t0);
  return static_cast<double>(k);
}

}  // namespace

Box floor_box(FloorKind kind, const GtTracklet& t, std::size_t k) {
  const Box& first = t.frames.front().box;
  if (kind == FloorKind::first_box || k == 0 || t.frames.size() < 2) return first;
  const Box& second = t.frames[1].box;
  const double s = step_fraction(t, k);
  const double turn = std::remainder(second.yaw() - first.yaw(), 2 * std::numbers::pi);
  return Box::from_yaw(first.center + s * (second.center - first.center), first.wlh,
                       std::remainder(first.yaw() + s * turn, 2 * std::numbers::pi));
}

contracts::TrackRecordSet floor_predictions(const GroundTruth& gt) {
  contracts::TrackRecordSet p;
  p.file = "(floor rows, from the ground truth)";
  for (const Floor& f : floors()) p.runs.push_back({f.label, ""});
  for (const GtTracklet& t : gt.tracklets) {
    for (std::size_t k = 0; k < t.frames.size(); ++k) {
      for (std::size_t r = 0; r < floors().size(); ++r) {
        contracts::TrackRecord rec;
        rec.tracklet = t.token;
        rec.sample = t.frames[k].sample_token;
        rec.run = static_cast<int>(r);
        rec.box = floor_box(floors()[r].kind, t, k);
        p.records.push_back(rec);
      }
    }
  }
  return p;
}

}  // namespace sot::eval

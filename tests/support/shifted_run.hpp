#pragma once
// A run of records made from the ground truth: every GT box moved by `dx` along x, one record per
// GT frame, lines numbered from 1 (the engine's tests score it against the same ground truth).
#include <string>

#include "eval/ground_truth.hpp"
#include "src/contracts/records.hpp"

namespace sot::testing {

inline contracts::TrackRecordSet shifted_run(const eval::GroundTruth& gt, const std::string& tracker, double dx,
                                             const std::string& variant = "") {
  contracts::TrackRecordSet s;
  s.file = tracker + ".jsonl";
  s.runs = {{tracker, variant}};
  for (const auto& t : gt.tracklets)
    for (const auto& f : t.frames) {
      contracts::TrackRecord r;
      r.tracklet = t.token;
      r.sample = f.sample_token;
      r.box = f.box;
      r.box.center.x() += dx;
      r.line = static_cast<int>(s.records.size()) + 1;
      s.records.push_back(r);
    }
  return s;
}

}  // namespace sot::testing

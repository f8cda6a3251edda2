#include "src/contracts/dataset.hpp"

#include <cstdio>
#include <sstream>

#include "src/core/error.hpp"

namespace sot::contracts {

int ProtocolFingerprint::total_tracklets() const {
  int n = 0;
  for (const auto& [_, c] : per_category) n += c.tracklets;
  return n;
}

long ProtocolFingerprint::total_frames() const {
  long n = 0;
  for (const auto& [_, c] : per_category) n += c.frames;
  return n;
}

std::string ProtocolFingerprint::to_text() const {
  std::ostringstream out;
  out << "dataset: " << version << "  split: " << split << "\n";
  out << "rule: " << rule << "\n";
  char line[128];
  std::snprintf(line, sizeof line, "%-12s %10s %10s\n", "category", "tracklets", "frames");
  out << line;
  for (const auto& name : category_order) {
    const auto it = per_category.find(name);
    const CategoryCount c = it == per_category.end() ? CategoryCount{} : it->second;
    std::snprintf(line, sizeof line, "%-12s %10d %10ld\n", name.c_str(), c.tracklets, c.frames);
    out << line;
  }
  std::snprintf(line, sizeof line, "%-12s %10d %10ld\n", "Total", total_tracklets(), total_frames());
  out << line;
  return out.str();
}

FirstBox first_box(const Tracklet& tracklet) {
  if (tracklet.frames.empty())
    throw InputError("", "tracklet " + tracklet.instance_token.str(), "the tracklet has no frames");
  return {tracklet.instance_token, tracklet.category, tracklet.frames.front().sample_token, tracklet.frames.front().gt_box};
}

}  // namespace sot::contracts

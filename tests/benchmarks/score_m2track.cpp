// Per-category accuracy of `m2track-style` with what `sotbench run` does not report: the share of
// fallback frames (answered by the motion prior) and the tracker's time per frame. Every tracklet of
// the chosen categories of a dataset's val split, through the runner's inner loop (previous-result
// reference boxes, the protocol), scored with the OPE engine's functions
// (tests/support/tracker_scoring.hpp), beside the standing-still floor. Its Success / Precision are
// those of `sotbench run` on the same data (configs/experiments/classical.json, m2track-style rows).
//   score_m2track DATAROOT VERSION [--cues] [--params JSON] [--categories Car,Pedestrian,...]
// --cues: virtual cues from the dataset's mask files (default cue config) on every frame.
// Prints one Markdown row per category: tracklets, frames, Success / Precision, the floor's,
// the share of fallback frames and the tracker's time per frame (one core, frames read from disk
// outside the timing).
#include <cstdio>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

#include "src/core/params.hpp"
#include "src/trackers/m2track_style/m2track_style.hpp"
#include "tests/support/tracker_scoring.hpp"

int main(int argc, char** argv) try {
  using namespace sot;
  if (argc < 3) {
    std::fprintf(stderr, "usage: score_m2track DATAROOT VERSION [--cues] [--params JSON] [--categories A,B]\n");
    return 2;
  }
  bool cues = false;
  nlohmann::json j = nlohmann::json::object();
  std::vector<std::string> categories;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--cues") {
      cues = true;
    } else if (a == "--params" && i + 1 < argc) {
      j = params::parse(argv[++i], "--params");
    } else if (a == "--categories" && i + 1 < argc) {
      std::stringstream list(argv[++i]);
      for (std::string c; std::getline(list, c, ',');) categories.push_back(c);
    } else {
      std::fprintf(stderr, "score_m2track: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  const trackers::M2TrackParams p = trackers::m2track_params_schema().read(j, "--params");
  const auto dataset = nuscenes::Dataset::open(argv[1], argv[2]);
  testing::StepOptions options;
  if (cues) options.cues = cues::CueConfig{};
  if (categories.empty()) categories = nuscenes::build_tracklets(dataset, {}, {}).fingerprint.category_order;
  std::printf("m2track-style on %s (%s), cues %s, params %s\n", argv[2], argv[1], cues ? "on" : "off",
              trackers::m2track_params_schema().to_json(p).dump().c_str());
  std::printf("| category | tracklets | frames | Success | Precision | standing still | fallback frames | us/frame |\n|---|---|---|---|---|---|---|---|\n");
  for (const auto& category : categories) {
    const auto tracklets = testing::tracklets_of(dataset, category);
    if (tracklets.empty()) continue;
    const auto r = testing::run_tracker(dataset, tracklets, [&] { return std::make_unique<trackers::M2TrackStyleTracker>(p); }, options);
    const auto s = eval::finalize(r.counts);
    const auto still = eval::finalize(testing::standing_still(tracklets));
    std::printf("| %s | %zu | %lld | %.2f | %.2f | %.2f / %.2f | %.1f%% | %.0f |\n", category.c_str(), tracklets.size(),
                static_cast<long long>(r.counts.frames), s->success, s->precision, still->success, still->precision,
                100.0 * static_cast<double>(r.fallbacks) / static_cast<double>(r.counts.frames),
                1e6 * r.seconds / static_cast<double>(r.counts.frames));
    std::fflush(stdout);
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "score_m2track: %s\n", e.what());
  return 2;
}

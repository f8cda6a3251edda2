#include <gtest/gtest.h>
#include <cstdio>
#include <cstdlib>
#include "datasets/nuscenes/dataset.hpp"
#include "datasets/nuscenes/tracklets.hpp"
#include "eval/overlap.hpp"
#include "src/cues/config.hpp"
#include "src/cues/generator.hpp"
#include "src/cues/mask_source.hpp"
#include "src/runner/track_tracklet.hpp"
#include "src/trackers/p2p_style/p2p_style.hpp"
using namespace sot;
TEST(Debug, PerTracklet) {
  const char* root = std::getenv("DBG_ROOT");
  if (!root) GTEST_SKIP();
  const char* js = std::getenv("SOTBENCH_P2P_PARAMS");
  const auto params = trackers::p2p_style_params_schema().read(js ? nlohmann::json::parse(js) : nlohmann::json::object(), "x");
  const auto d = nuscenes::Dataset::open(root, std::getenv("DBG_VERSION"));
  const auto set = nuscenes::build_tracklets(d, {}, {std::getenv("DBG_CAT")});
  runner::TrackletOptions options;
  const cues::CueConfig cc{};
  if (std::getenv("DBG_CUES")) options.cues = [&](contracts::Frame& f, const nuscenes::TrackletFrame&) { cues::append_cues(f, cues::generate_cues(f, cues::load_masks(f, cues::MaskSource{}), cc)); };
  const bool verbose = std::getenv("DBG_V");
  for (const auto& t : set.tracklets) {
    trackers::P2PStyleTracker tr(params);
    const auto r = runner::track_tracklet(d, t, tr, options);
    double so = 0, ss = 0; int pts = 0, fb = 0;
    for (size_t k = 1; k < t.frames.size(); ++k) {
      const auto& gt = t.frames[k].gt_box; const auto& b = r.frames[k].output.box;
      so += eval::overlap(b, gt); ss += eval::overlap(t.frames[0].gt_box, gt); pts += r.frames[k].points_in_gt_box; fb += r.frames[k].output.fallback;
      if (verbose) printf("   k%zu gtpts %d used %d fb %d err %.2f ov %.2f gtstep %.2f dz %.2f\n", k, r.frames[k].points_in_gt_box, r.frames[k].output.points_used, (int)r.frames[k].output.fallback, eval::center_error(b, gt), eval::overlap(b, gt), (gt.center - t.frames[k-1].gt_box.center).norm(), b.center.z()-gt.center.z());
    }
    const double n = double(t.frames.size() - 1);
    printf("%s n=%zu pts/frame %.0f fb %d ov %.2f still %.2f dist %.1f\n", t.instance_token.str().substr(0,8).c_str(), t.frames.size(), pts / n, fb, so / n, ss / n, t.frames[0].ego_distance);
  }
}

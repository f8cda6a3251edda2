#include "src/app/cue_pass.hpp"

#include <atomic>
#include <cstdio>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "src/app/progress_line.hpp"
#include "src/cues/cache.hpp"
#include "src/cues/generator.hpp"
#include "src/cues/keyframe_cues.hpp"

namespace sot::app {

void parallel_keyframes(std::size_t count, int threads, const std::string& progress, const std::function<void(std::size_t)>& work) {
  std::atomic<std::size_t> done{0};
  ProgressLine line;
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, count, [&](std::size_t i) {
      work(i);
      const std::size_t n = ++done;
      if (progress.empty()) return;
      line.update(n == count, [&] {
        const double s = line.seconds();
        char text[160];
        std::snprintf(text, sizeof text, "%s: %zu / %zu keyframes, %.1f s, ETA %.0f s", progress.c_str(), n, count, s,
                      s / static_cast<double>(n) * static_cast<double>(count - n));
        return std::string(text);
      });
    });
  });
}

CuePassResult run_cue_pass(const contracts::Dataset& dataset, const std::vector<contracts::Keyframe>& keyframes,
                           const std::optional<cues::CueConfig>& config, const masks::MaskSource& source,
                           const cues::VirtualPoints& points, int threads, const std::string& progress) {
  struct PerKeyframe {
    std::vector<cues::BoxPoints> points;
    cues::AssociationQuality quality;
    std::size_t masks = 0, masks_with_lidar = 0;
    bool without_file = false;
  };
  std::vector<PerKeyframe> results(keyframes.size());
  parallel_keyframes(keyframes.size(), threads, progress, [&](std::size_t i) {
    const contracts::Keyframe& k = keyframes[i];
    const contracts::Frame f = dataset.frame(k.keyframe, true);
    PerKeyframe& r = results[i];
    if (config) {
      const cues::CueSet set = cues::keyframe_cues(f, {&dataset, k.keyframe}, source, points, *config);
      r.without_file = set.without_file;
      r.points = cues::count_box_points(k, f.points.xyz, set.global_xyz());
      r.quality.add(cues::fit_cues(f, k, set));
      r.masks = set.masks.size();
      r.masks_with_lidar = set.masks_with_lidar();
    } else {
      r.points = cues::count_box_points(k, f.points.xyz, Eigen::Matrix3Xd(3, 0));
    }
  });
  CuePassResult out;
  for (PerKeyframe& r : results) {  // keyframe order: the same totals on any thread count
    out.box_points.push_back(std::move(r.points));
    out.quality.merge(r.quality);
    out.masks += r.masks;
    out.masks_with_lidar += r.masks_with_lidar;
    out.without_file += r.without_file;
  }
  return out;
}

}  // namespace sot::app

#include "src/cues/generator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "src/cues/mask_runs.hpp"
#include "src/cues/pixel_index.hpp"
#include "src/cues/projection.hpp"
#include "src/core/splitmix.hpp"

namespace sot::cues {
namespace {

// The float32 nearest a double, as a double. The store through volatile keeps the rounding: GCC 12
// at -O3 dropped a plain double -> float -> double cast in the loop below (measured: the cues came
// out unrounded), which would make exported files differ from the cues tracked.
double as_float32(double v) {
  volatile float f = static_cast<float>(v);
  return static_cast<double>(f);
}

// A small, fully specified generator (the standard distributions differ between libraries).
struct Rng {
  std::uint64_t state;
  std::uint64_t next() { return splitmix64(state++); }
  // Uniform in [0, n) (multiply-shift; bias below 2^-40 for the sizes used here).
  std::int64_t below(std::int64_t n) {
    __extension__ using u128 = unsigned __int128;  // GCC/Clang extension (-Wpedantic)
    return static_cast<std::int64_t>((static_cast<u128>(next()) * static_cast<std::uint64_t>(n)) >> 64);
  }
};

// count distinct indices of [0, area), uniformly, in draw order; when area < count every index
// once (random order) and then copies of the first drawn one (the release's padding).
std::vector<std::int64_t> draw_indices(std::int64_t area, int count, Rng& rng) {
  std::vector<std::int64_t> out;
  out.reserve(static_cast<std::size_t>(count));
  if (area <= count) {
    for (std::int64_t i = 0; i < area; ++i) out.push_back(i);
    for (std::int64_t i = area - 1; i > 0; --i) std::swap(out[static_cast<std::size_t>(i)], out[static_cast<std::size_t>(rng.below(i + 1))]);
    while (static_cast<int>(out.size()) < count) out.push_back(out.front());
    return out;
  }
  // Floyd's algorithm: a uniform subset of size count.
  std::vector<std::int64_t> sorted;
  sorted.reserve(static_cast<std::size_t>(count));
  for (std::int64_t j = area - count; j < area; ++j) {
    const std::int64_t t = rng.below(j + 1);
    const std::int64_t pick = std::binary_search(sorted.begin(), sorted.end(), t) ? j : t;
    sorted.insert(std::upper_bound(sorted.begin(), sorted.end(), pick), pick);
    out.push_back(pick);
  }
  return out;
}

struct MaskPoints {
  std::vector<PixelPoint> pixels;
  std::vector<float> depth;
  std::vector<int> scan_index;
};

// The robust association's inliers: depth within max(gate_m, 3 sigma) of the mask's median depth,
// sigma estimated as 1.4826 * MAD.
std::vector<int> depth_inliers(const std::vector<float>& depth, double gate_m) {
  std::vector<float> d = depth;
  const auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
  std::nth_element(d.begin(), mid, d.end());
  const double median = *mid;
  for (auto& x : d) x = static_cast<float>(std::abs(x - median));
  std::nth_element(d.begin(), mid, d.end());
  const double gate = std::max(gate_m, 3.0 * 1.4826 * *mid);
  std::vector<int> in;
  for (std::size_t i = 0; i < depth.size(); ++i)
    if (std::abs(depth[i] - median) <= gate) in.push_back(static_cast<int>(i));
  return in;
}

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (const unsigned char c : s) h = (h ^ c) * 0x100000001B3ull;
  return h;
}

}  // namespace

std::uint64_t mask_seed(std::uint64_t seed, const Token& lidar_token, const std::string& channel, int mask) {
  std::uint64_t h = splitmix64(seed);
  h = splitmix64(h ^ lidar_token.hi);
  h = splitmix64(h ^ lidar_token.lo);
  h = splitmix64(h ^ fnv1a(channel));
  return splitmix64(h ^ static_cast<std::uint64_t>(mask));
}

std::size_t CueSet::masks_with_lidar() const {
  return static_cast<std::size_t>(std::count_if(masks.begin(), masks.end(), [](const MaskSummary& m) { return m.lidar_points > 0; }));
}

Eigen::Matrix3Xd CueSet::global_xyz() const {
  Eigen::Matrix3Xd xyz(3, static_cast<Eigen::Index>(cues.size()));
  for (std::size_t i = 0; i < cues.size(); ++i) xyz.col(static_cast<Eigen::Index>(i)) = cues[i].global_xyz;
  return xyz;
}

Eigen::Matrix3Xd CueSet::lidar_xyz() const {
  Eigen::Matrix3Xd xyz(3, static_cast<Eigen::Index>(cues.size()));
  for (std::size_t i = 0; i < cues.size(); ++i) xyz.col(static_cast<Eigen::Index>(i)) = cues[i].lidar_xyz;
  return xyz;
}

CueSet generate_cues(const contracts::Frame& frame, const std::vector<masks::MaskFile>& masks, const CueConfig& config) {
  if (masks.size() != frame.cameras.size())
    throw std::invalid_argument("generate_cues: " + std::to_string(masks.size()) + " mask files for " +
                                std::to_string(frame.cameras.size()) + " cameras");
  CueSet out;
  const Transform lidar2global = frame.lidar2global();
  const ProjectionOptions projection{config.min_depth_m, config.margin_px};
  const bool use_k = config.association == "median" || config.association == "front";
  const int k = use_k ? config.k : 1;
  std::vector<int> neighbours;
  for (std::size_t c = 0; c < frame.cameras.size(); ++c) {
    const masks::MaskFile& file = masks[c];
    if (file.width <= 0 || file.height <= 0 || file.instances.empty()) continue;
    const contracts::CameraView& view = frame.cameras[c];
    const contracts::CameraModel camera = contracts::CameraModel::of(frame, view, file.width, file.height);
    const contracts::CameraModel::Lifter lift(camera);

    // The masks that pass the filters, in file order.
    std::vector<int> kept;
    std::vector<MaskRuns> runs;
    for (std::size_t m = 0; m < file.instances.size(); ++m) {
      const auto& inst = file.instances[m];
      if (inst.score < config.score_threshold) continue;
      if (!config.classes.empty() && std::find(config.classes.begin(), config.classes.end(), inst.label) == config.classes.end())
        continue;
      kept.push_back(static_cast<int>(m));
      runs.emplace_back(inst.rle);
    }
    if (kept.empty()) continue;

    // Ownership: the first kept mask covering the point's pixel.
    std::vector<MaskPoints> owned(kept.size());
    for (const ProjectedPoint& p : project_points(frame.sensor_points.xyz, camera, projection)) {
      for (std::size_t m = 0; m < runs.size(); ++m) {
        if (!runs[m].contains(p.px, p.py)) continue;
        owned[m].pixels.push_back({p.px, p.py});
        owned[m].depth.push_back(p.depth);
        owned[m].scan_index.push_back(p.index);
        break;
      }
    }

    for (std::size_t m = 0; m < kept.size(); ++m) {
      const auto& inst = file.instances[static_cast<std::size_t>(kept[m])];
      MaskSummary summary{static_cast<int>(c), kept[m], inst.label, inst.score, static_cast<int>(owned[m].pixels.size()), 0.0, 0,
                          inst.annotation};
      const MaskPoints& pts = owned[m];
      for (const int i : pts.scan_index) out.foreground.push_back({i, static_cast<int>(c), kept[m]});
      if (pts.pixels.empty() || runs[m].area() == 0) {  // no LiDAR point: no cues
        out.masks.push_back(std::move(summary));
        continue;
      }
      double sum = 0;
      for (const float d : pts.depth) sum += d;
      summary.range_m = sum / static_cast<double>(pts.depth.size());
      const int count = cue_count(config, summary.range_m);

      // The robust association searches the depth inliers only.
      std::vector<int> inlier_map;
      std::vector<PixelPoint> search_pixels;
      if (config.association == "robust") {
        inlier_map = depth_inliers(pts.depth, config.gate_m);
        for (const int i : inlier_map) search_pixels.push_back(pts.pixels[static_cast<std::size_t>(i)]);
      } else {
        search_pixels = pts.pixels;
      }
      const PixelIndex index(std::move(search_pixels));

      Rng rng{mask_seed(config.seed, frame.lidar_token, view.channel, kept[m])};
      for (const std::int64_t draw : draw_indices(runs[m].area(), count, rng)) {
        int px = 0, py = 0;
        runs[m].pixel(draw, px, py);
        index.nearest(px, py, k, neighbours);
        if (!inlier_map.empty())
          for (int& n : neighbours) n = inlier_map[static_cast<std::size_t>(n)];
        int source = neighbours.front();
        if (config.association == "front") {
          for (const int n : neighbours)
            if (pts.depth[static_cast<std::size_t>(n)] < pts.depth[static_cast<std::size_t>(source)]) source = n;
        } else if (config.association == "median") {
          std::sort(neighbours.begin(), neighbours.end(), [&](int a, int b) {
            const float da = pts.depth[static_cast<std::size_t>(a)], db = pts.depth[static_cast<std::size_t>(b)];
            return da != db ? da < db : a < b;
          });
          source = neighbours[(neighbours.size() - 1) / 2];  // lower median: a real point's depth
        }
        Cue cue;
        cue.camera = static_cast<int>(c);
        cue.mask = kept[m];
        cue.source_point = pts.scan_index[static_cast<std::size_t>(source)];
        cue.px = px;
        cue.py = py;
        cue.depth = pts.depth[static_cast<std::size_t>(source)];
        // Lifted at the pixel's centre (the point of the pixel, floor u = px, nearest to all of it).
        // Rounded to float32, as the release's files hold them: a cue read back from an exported file
        // (virtual_points.hpp) is then bit for bit the generated one, and so are the tracks made with it.
        const Eigen::Vector3d lifted = lift(px + 0.5, py + 0.5, cue.depth);
        for (int a = 0; a < 3; ++a) cue.lidar_xyz[a] = as_float32(lifted[a]);
        cue.global_xyz = lidar2global * cue.lidar_xyz;
        out.cues.push_back(cue);
        ++summary.cues;
      }
      out.masks.push_back(std::move(summary));
    }
  }
  return out;
}

void append_cues(contracts::Frame& frame, const CueSet& cues) { frame.append_cues(cues.global_xyz()); }

}  // namespace sot::cues

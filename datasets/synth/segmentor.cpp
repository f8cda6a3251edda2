// The simulated segmentor: decide which agents are found (range, occlusion, size), merge touching
// neighbours of one class, predict each mask Mask R-CNN style (a noisy soft mask on a coarse grid
// over a jittered box, upsampled and thresholded, then eroded or dilated a little), add false
// positives on static structures, score, threshold, sort. Every random draw comes from a stream
// seeded by (seed, what it is for, agent id), so one agent's outcome does not depend on others.
#include "datasets/synth/segmentor.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "src/core/error.hpp"
#include "src/core/splitmix.hpp"

namespace sot::synth {

namespace {

// ---------------------------------------------------------------------------------------------
// Random streams: splitmix64, identical on every platform.

std::uint64_t mix(std::uint64_t x) { return sot::splitmix64(x); }

class Stream {
 public:
  Stream(std::uint64_t seed, std::uint64_t purpose, std::uint64_t a = 0, std::uint64_t b = 0)
      : state_(mix(mix(mix(seed) ^ purpose) ^ a) ^ mix(b + 0x51ed2701ULL)) {}
  std::uint64_t next() {
    const std::uint64_t out = sot::splitmix64(state_);
    state_ += kSplitmix64Gamma;
    return out;
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double normal() {  // Box-Muller
    const double u = 1.0 - uniform(), v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
  }
  int below(int n) { return static_cast<int>(uniform() * n); }
  int poisson(double mean) {  // Knuth; means here are small
    const double limit = std::exp(-mean);
    int k = 0;
    for (double p = uniform(); p > limit && k < 1000; p *= uniform()) ++k;
    return k;
  }

 private:
  std::uint64_t state_;
};

enum Purpose : std::uint64_t { kDetect = 1, kMerge = 2, kMask = 3, kFalsePositive = 4 };

double logistic(double x) { return 1.0 / (1.0 + std::exp(-x)); }

// ---------------------------------------------------------------------------------------------

struct Group {
  std::vector<int> members;  // agent ids
  std::string label;
  cv::Rect box;              // union of the members' visible boxes
  std::int64_t visible = 0, unoccluded = 0;
};

struct MaskCandidate {
  std::string label;
  float score = 0.0f;
  cv::Rect box;       // the predicted box (clipped to the image)
  cv::Mat1b mask;     // inside `box`
  int agent = -1;     // the agent id it shows (-1: a false positive)
};

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Border contacts between two agents: horizontally or vertically adjacent pixel pairs.
int contacts(const cv::Mat1i& ids, int a, int b, cv::Rect region) {
  region &= cv::Rect(0, 0, ids.cols, ids.rows);
  int n = 0;
  for (int y = region.y; y < region.y + region.height; ++y) {
    const std::int32_t* row = ids.ptr<std::int32_t>(y);
    const std::int32_t* up = y > 0 ? ids.ptr<std::int32_t>(y - 1) : nullptr;
    for (int x = region.x; x < region.x + region.width; ++x) {
      const std::int32_t v = row[x];
      if (v != a && v != b) continue;
      const std::int32_t other = v == a ? b : a;
      if (x > 0 && row[x - 1] == other) ++n;
      if (up != nullptr && up[x] == other) ++n;
    }
  }
  return n;
}

/// Mean of a binary image (non-zero = 1) over grid x grid cells with integer pixel edges, in
/// 0..255 (cells narrower than a pixel take the nearest pixel).
cv::Mat1b grid_average(const cv::Mat1b& bin, int grid) {
  const int W = bin.cols, H = bin.rows;
  auto edges = [grid](int n) {
    std::vector<int> e(static_cast<std::size_t>(grid) + 1);
    for (int i = 0; i <= grid; ++i) e[i] = static_cast<int>(static_cast<std::int64_t>(i) * n / grid);
    return e;
  };
  const std::vector<int> xe = edges(W), ye = edges(H);
  cv::Mat1b out(grid, grid);
  std::vector<std::int32_t> column_sums(static_cast<std::size_t>(W));
  for (int j = 0; j < grid; ++j) {
    const int y0 = std::min(ye[j], H - 1), y1 = std::max(y0 + 1, ye[j + 1]);
    std::fill(column_sums.begin(), column_sums.end(), 0);
    for (int y = y0; y < y1; ++y) {
      const std::uint8_t* row = bin.ptr<std::uint8_t>(y);
      for (int x = 0; x < W; ++x) column_sums[x] += row[x] != 0;
    }
    for (int i = 0; i < grid; ++i) {
      const int x0 = std::min(xe[i], W - 1), x1 = std::max(x0 + 1, xe[i + 1]);
      std::int64_t sum = 0;
      for (int x = x0; x < x1; ++x) sum += column_sums[x];
      out(j, i) = static_cast<std::uint8_t>((sum * 255 + (x1 - x0) * (y1 - y0) / 2) / ((x1 - x0) * (y1 - y0)));
    }
  }
  return out;
}

/// Mask R-CNN style prediction of the mask of `truth` (a binary mask over `truth_box`): soft mask
/// on a grid over a jittered box, noise, upsampling, a jittered threshold, erosion or dilation.
/// Returns false when nothing is left.
bool predict_mask(const cv::Mat1b& truth, const cv::Rect& truth_box, const cv::Size& image, const SegmentorParams& p,
                  Stream& rng, MaskCandidate& out) {
  const double w = truth_box.width, h = truth_box.height;
  const double bx0 = truth_box.x + p.box_jitter * w * rng.normal(), bx1 = truth_box.x + w + p.box_jitter * w * rng.normal();
  const double by0 = truth_box.y + p.box_jitter * h * rng.normal(), by1 = truth_box.y + h + p.box_jitter * h * rng.normal();
  const cv::Rect box = cv::Rect(cv::Point(static_cast<int>(std::lround(std::min(bx0, bx1))), static_cast<int>(std::lround(std::min(by0, by1)))),
                                cv::Point(static_cast<int>(std::lround(std::max(bx0, bx1))), static_cast<int>(std::lround(std::max(by0, by1))))) &
                       cv::Rect(0, 0, image.width, image.height);
  if (box.width < 1 || box.height < 1) return false;
  // Truth resampled on the predicted box (zeros outside the truth box).
  cv::Mat1b in_box(box.size(), std::uint8_t{0});
  const cv::Rect common = box & truth_box;
  if (common.area() == 0) return false;
  truth(common - truth_box.tl()).copyTo(in_box(common - box.tl()));
  // Soft mask on the grid (area average), noise, back to the box size (bilinear) and threshold;
  // the full-resolution steps run on 8-bit images (soft values in 1/255 steps).
  const int grid = p.mask_grid;
  const cv::Mat1b small = grid_average(in_box, grid);
  cv::Mat1b soft(grid, grid);
  for (int r = 0; r < grid; ++r)
    for (int c = 0; c < grid; ++c) soft(r, c) = cv::saturate_cast<std::uint8_t>(small(r, c) + 255.0 * p.mask_noise * rng.normal());
  cv::Mat1b up;
  cv::resize(soft, up, box.size(), 0, 0, cv::INTER_LINEAR);
  const double threshold = p.mask_threshold + p.mask_threshold_jitter * rng.normal();
  cv::Mat1b mask;
  cv::compare(up, cv::Scalar(255.0 * threshold), mask, cv::CMP_GT);
  const int radius = p.boundary_px_max > 0 ? rng.below(2 * p.boundary_px_max + 1) - p.boundary_px_max : 0;
  if (radius != 0) {
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * std::abs(radius) + 1, 2 * std::abs(radius) + 1));
    if (radius > 0) {
      cv::dilate(mask, mask, kernel);
    } else {
      cv::erode(mask, mask, kernel, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    }
  }
  if (cv::countNonZero(mask) == 0) return false;
  out.box = box;
  out.mask = mask;
  return true;
}

// A false-positive blob: an ellipse around a seed pixel; on a structure it follows the
// structure's silhouette (pixels of similar depth).
bool false_positive(const RenderedView& view, const SegmentorParams& p, Stream& rng, MaskCandidate& out) {
  const int W = view.object.cols, H = view.object.rows;
  const bool on_structure = rng.uniform() < p.false_positive_on_structure;
  int sx = -1, sy = -1;
  for (int attempt = 0; attempt < 32 && sx < 0; ++attempt) {
    const int x = rng.below(W), y = rng.below(H);
    if (on_structure ? view.is_static_structure(x, y) : view.object(y, x) < 0 && view.depth(y, x) > 0.0f) sx = x, sy = y;
  }
  if (sx < 0) return false;
  const double diameter = p.false_positive_min_px * std::pow(p.false_positive_max_px / p.false_positive_min_px, rng.uniform());
  const double aspect = std::exp(0.7 * (2.0 * rng.uniform() - 1.0));  // height / width
  const double rx = 0.5 * diameter / std::sqrt(aspect), ry = 0.5 * diameter * std::sqrt(aspect);
  const cv::Rect box = cv::Rect(cv::Point(static_cast<int>(sx - rx), static_cast<int>(sy - ry)),
                                cv::Point(static_cast<int>(sx + rx) + 1, static_cast<int>(sy + ry) + 1)) &
                       cv::Rect(0, 0, W, H);
  cv::Mat1b blob(box.size(), std::uint8_t{0});
  const float seed_depth = view.depth(sy, sx);
  for (int y = box.y; y < box.y + box.height; ++y)
    for (int x = box.x; x < box.x + box.width; ++x) {
      const double u = (x - sx) / rx, v = (y - sy) / ry;
      if (u * u + v * v > 1.0 || view.object(y, x) >= 0 || view.depth(y, x) <= 0.0f) continue;
      if (on_structure && !(view.is_static_structure(x, y) && std::abs(view.depth(y, x) - seed_depth) < 0.1f * seed_depth))
        continue;
      blob(y - box.y, x - box.x) = 1;
    }
  if (cv::countNonZero(blob) < 0.5 * p.false_positive_min_px * p.false_positive_min_px) return false;
  const double u = rng.uniform();
  out.score = static_cast<float>(p.false_positive_score_min + (p.false_positive_score_max - p.false_positive_score_min) * u * u);
  out.label = p.false_positive_classes[static_cast<std::size_t>(rng.below(static_cast<int>(p.false_positive_classes.size())))];
  return predict_mask(blob, box, cv::Size(W, H), p, rng, out);
}

}  // namespace

masks::MaskFile simulate_segmentor(const RenderedView& view, const std::vector<ViewObject>& objects,
                                   const SegmentorParams& params, std::uint64_t seed) {
  return simulate_segmentor_with_sources(view, objects, params, seed).masks;
}

SegmentorOutput simulate_segmentor_with_sources(const RenderedView& view, const std::vector<ViewObject>& objects,
                                                const SegmentorParams& params, std::uint64_t seed) {
  const int n = static_cast<int>(view.visible_pixels.size());
  if (static_cast<int>(objects.size()) < n || view.unoccluded_pixels.size() != view.visible_pixels.size() ||
      view.visible_box.size() != view.visible_pixels.size())
    throw std::invalid_argument("simulate_segmentor: objects or view statistics do not cover every agent id of the view");
  const cv::Size image(view.object.cols, view.object.rows);
  SegmentorOutput result;
  masks::MaskFile& out = result.masks;
  out.width = image.width;
  out.height = image.height;

  // 1. Which agents the segmentor finds.
  std::vector<char> found(n, 0);
  for (int i = 0; i < n; ++i) {
    const std::int64_t visible = view.visible_pixels[i];
    if (objects[i].segmentor_class.empty() || visible < params.min_visible_pixels) continue;
    const double occluded = view.unoccluded_pixels[i] > 0
                                ? std::clamp(1.0 - static_cast<double>(visible) / static_cast<double>(view.unoccluded_pixels[i]), 0.0, 1.0)
                                : 0.0;
    const double p_detect = (1.0 - params.miss_base) *
                            (1.0 - logistic((objects[i].distance - params.miss_range_mid_m) / params.miss_range_width_m)) *
                            (1.0 - std::pow(occluded, params.miss_occlusion_power)) *
                            (1.0 - std::exp(-static_cast<double>(visible - params.min_visible_pixels) / params.miss_size_pixels));
    Stream rng(seed, kDetect, static_cast<std::uint64_t>(i));
    found[i] = rng.uniform() < p_detect;
  }

  // 2. Touching found neighbours of one class may come out as one mask.
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (int a = 0; a < n; ++a) {
    if (!found[a]) continue;
    const cv::Rect ga(view.visible_box[a].x - 1, view.visible_box[a].y - 1, view.visible_box[a].width + 2, view.visible_box[a].height + 2);
    for (int b = a + 1; b < n; ++b) {
      if (!found[b] || objects[b].segmentor_class != objects[a].segmentor_class) continue;
      const cv::Rect overlap = ga & view.visible_box[b];
      if (overlap.area() == 0) continue;
      cv::Rect region(overlap.x - 1, overlap.y - 1, overlap.width + 2, overlap.height + 2);
      if (contacts(view.object, a, b, region) < params.merge_min_contact_px) continue;
      Stream rng(seed, kMerge, static_cast<std::uint64_t>(a), static_cast<std::uint64_t>(b));
      if (rng.uniform() < params.merge_probability) parent[find_root(parent, b)] = find_root(parent, a);
    }
  }
  std::vector<Group> groups;
  std::vector<int> group_of(n, -1);
  for (int i = 0; i < n; ++i) {
    if (!found[i]) continue;
    const int r = find_root(parent, i);
    if (group_of[r] < 0) {
      group_of[r] = static_cast<int>(groups.size());
      groups.push_back(Group{{}, objects[i].segmentor_class, view.visible_box[i], 0, 0});
    }
    Group& g = groups[group_of[r]];
    g.members.push_back(i);
    g.box |= view.visible_box[i];
    g.visible += view.visible_pixels[i];
    g.unoccluded += view.unoccluded_pixels[i];
  }

  // 3. Masks and scores of the found groups.
  std::vector<MaskCandidate> candidates;
  for (const Group& g : groups) {
    cv::Mat1b truth(g.box.size(), std::uint8_t{0});
    for (int m : g.members) {
      cv::Mat1b mine;
      cv::compare(view.object(g.box), cv::Scalar(m), mine, cv::CMP_EQ);
      truth |= mine;
    }
    const int first = g.members.front();
    Stream rng(seed, kMask, static_cast<std::uint64_t>(first));
    const double occluded = g.unoccluded > 0 ? std::clamp(1.0 - static_cast<double>(g.visible) / static_cast<double>(g.unoccluded), 0.0, 1.0) : 0.0;
    const double logit = params.score_logit_bias +
                         params.score_logit_per_log_area * std::log(static_cast<double>(g.visible) / params.score_reference_pixels) -
                         params.score_logit_per_occlusion * occluded + params.score_logit_noise * rng.normal();
    MaskCandidate c;
    c.label = g.label;
    c.score = static_cast<float>(logistic(logit));
    for (int m : g.members)  // the member most of the mask shows (members are in increasing id)
      if (c.agent < 0 || view.visible_pixels[static_cast<std::size_t>(m)] > view.visible_pixels[static_cast<std::size_t>(c.agent)]) c.agent = m;
    if (predict_mask(truth, g.box, image, params, rng, c)) candidates.push_back(std::move(c));
  }

  // 4. False positives.
  Stream fp_rng(seed, kFalsePositive);
  const int num_fp = params.false_positive_classes.empty() ? 0 : fp_rng.poisson(params.false_positives_per_image);
  for (int k = 0; k < num_fp; ++k) {
    Stream rng(seed, kFalsePositive, static_cast<std::uint64_t>(k) + 1);
    MaskCandidate c;
    if (false_positive(view, params, rng, c)) candidates.push_back(std::move(c));
  }

  // 5. Threshold, best first, at most max_instances.
  std::erase_if(candidates, [&](const MaskCandidate& c) { return c.score < params.score_threshold; });
  std::stable_sort(candidates.begin(), candidates.end(), [](const MaskCandidate& a, const MaskCandidate& b) { return a.score > b.score; });
  if (static_cast<int>(candidates.size()) > params.max_instances) candidates.resize(static_cast<std::size_t>(params.max_instances));
  out.instances.reserve(candidates.size());
  for (const MaskCandidate& c : candidates) {
    masks::MaskInstance inst;
    inst.label = c.label;
    inst.score = c.score;
    inst.box_xyxy = {static_cast<float>(c.box.x), static_cast<float>(c.box.y), static_cast<float>(c.box.x + c.box.width),
                     static_cast<float>(c.box.y + c.box.height)};
    inst.rle = masks::encode_roi(c.mask, c.box.x, c.box.y, image.height, image.width);
    out.instances.push_back(std::move(inst));
    result.source_agent.push_back(c.agent);
  }
  return result;
}

}  // namespace sot::synth

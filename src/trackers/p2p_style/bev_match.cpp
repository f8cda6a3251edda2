#include "src/trackers/p2p_style/bev_match.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace sot::trackers::p2p {

namespace {

struct Grid {
  int cols = 1, rows = 1;  ///< odd, so that cell (cols - 1) / 2 is centred on 0
  double cell = 0.15;
};

int odd_cells(double half, double cell) { return 2 * static_cast<int>(std::floor(half / cell)) + 1; }

// One map of `points` rotated by `yaw` about the origin. Points outside the grid are dropped.
cv::Mat rasterise(const Eigen::Matrix3Xf& points, double yaw, const Grid& g, const SearchExtent& extent,
                  const BevMatchConfig& config) {
  const int channels = config.feature == BevFeature::both ? 2 : 1;
  cv::Mat map(g.rows, g.cols, channels == 2 ? CV_32FC2 : CV_32FC1, cv::Scalar::all(0));
  const float c = static_cast<float>(std::cos(yaw)), s = static_cast<float>(std::sin(yaw));
  const float inv_cell = static_cast<float>(1.0 / g.cell);
  const float ci = static_cast<float>((g.cols - 1) / 2), cj = static_cast<float>((g.rows - 1) / 2);
  const float z_lo = static_cast<float>(extent.z_lo);
  const float inv_h = static_cast<float>(1.0 / std::max(extent.z_hi - extent.z_lo, 1e-6));
  const float cap = static_cast<float>(config.occupancy_cap);
  for (Eigen::Index k = 0; k < points.cols(); ++k) {
    const float x = c * points(0, k) - s * points(1, k), y = s * points(0, k) + c * points(1, k);
    const int i = static_cast<int>(std::lround(x * inv_cell + ci)), j = static_cast<int>(std::lround(y * inv_cell + cj));
    if (i < 0 || j < 0 || i >= g.cols || j >= g.rows) continue;
    const float h = std::clamp((points(2, k) - z_lo) * inv_h, 0.0f, 1.0f);
    float* cellp = map.ptr<float>(j) + i * channels;
    switch (config.feature) {
      case BevFeature::occupancy: cellp[0] = std::min(cellp[0] + 1.0f, cap); break;
      case BevFeature::height: cellp[0] = std::max(cellp[0], 0.05f + h); break;
      case BevFeature::both:
        cellp[0] = std::min(cellp[0] + 1.0f / cap, 1.0f);
        cellp[1] = std::max(cellp[1], 0.05f + h);
        break;
    }
  }
  if (config.blur_cells > 0) cv::GaussianBlur(map, map, cv::Size(0, 0), config.blur_cells);
  return map;
}

// Offset of the parabola's vertex through (-1, l), (0, c), (1, r): in [-0.5, 0.5].
double parabola_vertex(double l, double c, double r) {
  const double den = l - 2 * c + r;
  if (!(den < 0)) return 0.0;
  return std::clamp(0.5 * (l - r) / den, -0.5, 0.5);
}

}  // namespace

BevMatch match_bev(const Eigen::Matrix3Xf& template_points, const Eigen::Vector2d& template_half,
                   const Eigen::Matrix3Xf& search_points, const SearchExtent& extent,
                   const BevMatchConfig& config, const Eigen::Vector2d& prior_offset, const Eigen::Vector2d* static_offset) {
  return match_bev({WeightedTemplate{&template_points, 1.0}}, template_half, search_points, extent, config, prior_offset, static_offset);
}

BevMatch match_bev(const std::vector<WeightedTemplate>& all_templates, const Eigen::Vector2d& template_half,
                   const Eigen::Matrix3Xf& search_points, const SearchExtent& extent,
                   const BevMatchConfig& config, const Eigen::Vector2d& prior_offset, const Eigen::Vector2d* static_offset) {
  BevMatch best;
  std::vector<WeightedTemplate> templates;
  for (const WeightedTemplate& t : all_templates)
    if (t.points && t.points->cols() > 0 && t.weight > 0) templates.push_back(t);
  if (templates.empty() || search_points.cols() == 0 || config.yaw_offsets.empty()) return best;
  const double cell = config.cell_m;
  Grid search{odd_cells(extent.half_x, cell), odd_cells(extent.half_y, cell), cell};
  // The template window holds the box rotated by the largest yaw offset, leaving play to search.
  double max_yaw = 0;
  for (const double a : config.yaw_offsets) max_yaw = std::max(max_yaw, std::abs(a));
  const double cy = std::abs(std::cos(max_yaw)), sy = std::abs(std::sin(max_yaw));
  const double tx = cy * template_half.x() + sy * template_half.y(), ty = sy * template_half.x() + cy * template_half.y();
  Grid tmpl{std::min(odd_cells(tx, cell), search.cols - 2), std::min(odd_cells(ty, cell), search.rows - 2), cell};
  if (tmpl.cols < 1 || tmpl.rows < 1) return best;

  const cv::Mat search_map = rasterise(search_points, 0.0, search, extent, config);
  // Result cell (u, v) puts the template's centre at search cell (u + (tmpl.cols - 1) / 2, ...):
  // displacement (u - u0) * cell with u0 = (search.cols - tmpl.cols) / 2.
  const int u0 = (search.cols - tmpl.cols) / 2, v0 = (search.rows - tmpl.rows) / 2;
  double best_penalised = -std::numeric_limits<double>::infinity();
  cv::Mat best_result, prior_map;  // prior_map: the unrotated template's scores
  int best_u = 0, best_v = 0;
  for (const double yaw : config.yaw_offsets) {
    cv::Mat result;
    for (const WeightedTemplate& wt : templates) {
      const cv::Mat t = rasterise(*wt.points, yaw, tmpl, extent, config);
      cv::Mat one;
      cv::matchTemplate(search_map, t, one, config.score == BevScore::ccoeff_normed ? cv::TM_CCOEFF_NORMED : cv::TM_CCORR_NORMED);
      cv::patchNaNs(one, -1.0);  // flat windows
      if (result.empty()) {
        result = one * wt.weight;
      } else {
        cv::scaleAdd(one, wt.weight, result, result);
      }
    }
    bool improved = false;
    for (int v = 0; v < result.rows; ++v) {
      float* row = result.ptr<float>(v);
      for (int u = 0; u < result.cols; ++u) {
        const double dx = (u - u0) * cell - prior_offset.x(), dy = (v - v0) * cell - prior_offset.y();
        const double penalised = row[u] - config.prior_weight * std::sqrt(dx * dx + dy * dy);
        if (penalised > best_penalised) {
          best_penalised = penalised;
          best_u = u;
          best_v = v;
          best.yaw = yaw;
          best.score = row[u];
          improved = true;
        }
      }
    }
    if (improved) best_result = result;
    if (yaw == 0.0 || prior_map.empty()) prior_map = result;
  }
  if (best_result.empty() || best.score <= 0.0) return best;
  // Hysteresis: a peak hardly better than a kept position's own cell (unrotated template) keeps
  // that position: first standing still (the static decision), then the motion prior.
  const auto keep = [&](const Eigen::Vector2d& offset, double margin) {
    if (margin <= 0) return false;
    const int pu = static_cast<int>(std::lround(offset.x() / cell)) + u0, pv = static_cast<int>(std::lround(offset.y() / cell)) + v0;
    if (pu < 0 || pv < 0 || pu >= prior_map.cols || pv >= prior_map.rows) return false;
    const double score_there = prior_map.at<float>(pv, pu);
    if (best.score - score_there >= margin) return false;
    best.offset = offset;
    best.yaw = 0.0;
    best.score = score_there;
    best.found = true;
    return true;
  };
  if (static_offset && keep(*static_offset, config.static_margin)) return best;
  if (keep(prior_offset, config.stay_margin)) return best;
  const auto at = [&](int u, int v) { return static_cast<double>(best_result.at<float>(v, u)); };
  double du = 0, dv = 0;
  if (best_u > 0 && best_u + 1 < best_result.cols) du = parabola_vertex(at(best_u - 1, best_v), at(best_u, best_v), at(best_u + 1, best_v));
  if (best_v > 0 && best_v + 1 < best_result.rows) dv = parabola_vertex(at(best_u, best_v - 1), at(best_u, best_v), at(best_u, best_v + 1));
  best.offset = Eigen::Vector2d((best_u - u0 + du) * cell, (best_v - v0 + dv) * cell);
  best.found = true;
  return best;
}

}  // namespace sot::trackers::p2p

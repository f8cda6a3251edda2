#pragma once
// Points per annotation, raw and raw plus virtual cues (the paper's Fig. 1: "statistics of the
// number of points on nuScenes's car", raw and with MVCP cues). The raw count is recounted from
// the scan with the devkit's points-in-box rule (sot::count_points_in_box), not read from the
// table's num_lidar_pts. Shared by `sotbench cues` and `sotbench stats`.
#include <array>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "src/contracts/dataset.hpp"

namespace sot::cues {

/// The points inside one annotated box.
struct BoxPoints {
  int raw = 0;        ///< scan points inside the box (devkit rule, recounted)
  int with_cues = 0;  ///< raw plus the cues inside the box
};

/// One count per box of `keyframe` (keyframe.boxes order). `raw_global` is the keyframe's scan in
/// the global frame (Frame::points before cues are appended), `cues_global` the cues' global xyz
/// (3 x 0 without cues).
std::vector<BoxPoints> count_box_points(const contracts::Keyframe& keyframe, const Eigen::Matrix3Xd& raw_global,
                                        const Eigen::Matrix3Xd& cues_global);

/// The paper's three bins: 0 = fewer than 50 points, 1 = 50 to 300, 2 = more than 300.
inline constexpr std::array<const char*, 3> kCoarseBinNames = {"< 50", "50-300", "> 300"};
int coarse_bin(int points);

/// The finer, roughly logarithmic bins, aligned with the coarse edges: lower edges 0, 1, 2, 5,
/// 10, 20, 50, 100, 200, 301, 500, 1000, 2000, 5000 (bin i holds lower[i] <= points < lower[i+1]).
inline constexpr std::array<int, 14> kFineBinLower = {0, 1, 2, 5, 10, 20, 50, 100, 200, 301, 500, 1000, 2000, 5000};
int fine_bin(int points);
/// "0", "1", "2-4", ..., "200-300", "301-499", ..., "5000+".
std::string fine_bin_name(std::size_t bin);

/// Counts of annotations per bin, raw and raw plus cues.
struct PointHistogram {
  std::size_t annotations = 0;
  std::array<std::size_t, 3> raw{}, with_cues{};                    ///< coarse bins
  std::array<std::size_t, kFineBinLower.size()> raw_fine{}, with_cues_fine{};
  void add(const BoxPoints& p);
};

/// Per tracking category (each box's, as its dataset gives it; other categories as "(other)"), in name order.
std::map<std::string, PointHistogram> histograms_by_category(const std::vector<contracts::Keyframe>& keyframes,
                                                             const std::vector<std::vector<BoxPoints>>& counts);

/// The histogram a box counts in: its tracking category, "(other)" when it has none.
std::string category_of(const contracts::AnnotatedBox& box);

}  // namespace sot::cues

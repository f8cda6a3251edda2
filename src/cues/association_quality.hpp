#pragma once
// How well each virtual cue landed, measured against the object its mask shows (the mask's
// `annotation` token: the generator's segmentor and oracle masks know it). A cue is `inside` its
// own box enlarged 1.2x; otherwise it is `behind` or `in_front` of it when the camera ray through
// the cue crosses that enlarged box (the depth was wrong: the typical failure at mask borders,
// where the nearest LiDAR point is background), or `off` when the ray misses it (the mask covers
// pixels outside the object). For measuring only; trackers never see any of it.
#include <array>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "src/contracts/frame.hpp"
#include "src/core/box.hpp"
#include "src/cues/generator.hpp"
#include "src/contracts/dataset.hpp"
#include "src/masks/mask_source.hpp"

namespace sot::cues {

enum class CueFit { inside, behind, in_front, off, unknown };
inline constexpr std::array<const char*, 5> kCueFitNames = {"inside", "behind", "in_front", "off", "unknown"};

struct CueFitResult {
  CueFit fit = CueFit::unknown;
  /// Along the ray [m]: how far the cue lies beyond the enlarged box's far side (behind) or
  /// before its near side (in_front); 0 inside (and off).
  double depth_error_m = 0;
};

/// The fit of a cue at `cue_global` seen from the camera centre `camera_global` against `own`
/// enlarged `factor` times (the devkit's points-in-box rule for inside; a slab test for the ray).
CueFitResult fit_cue(const Box& own, const Eigen::Vector3d& camera_global, const Eigen::Vector3d& cue_global, double factor = 1.2);

/// Per cue of `set` (same order): its fit against the box of its mask's annotation among
/// `keyframe.boxes` (`unknown` when the mask names none, or one not in the keyframe), and whether
/// it lies inside 1.2x any box of the keyframe.
struct CueFits {
  std::vector<CueFitResult> own;
  std::vector<char> in_any_box;
};
CueFits fit_cues(const contracts::Frame& frame, const contracts::Keyframe& keyframe, const CueSet& set, double factor = 1.2);

/// What keeps a mask source from being measured here ("" when it can be): COCO results and PNG
/// masks name no annotation, so none of their cues has an own box and every fit would be unknown.
std::string own_box_problem(const masks::MaskSource& source);

/// Totals over many keyframes: counts per fit, cues inside any box, and the depth errors of the
/// cues behind (for their median).
struct AssociationQuality {
  std::size_t cues = 0, in_any_box = 0;
  std::array<std::size_t, 5> by_fit{};
  std::vector<double> behind_m, in_front_m;
  void add(const CueFits& fits);
  void merge(const AssociationQuality& other);
  std::size_t count(CueFit f) const { return by_fit[static_cast<std::size_t>(f)]; }
  /// Cues whose mask names a box of the keyframe (every fit but unknown).
  std::size_t with_own_box() const { return cues - count(CueFit::unknown); }
};

/// The lower median (0 for none); sorts a copy.
double median_of(std::vector<double> values);

}  // namespace sot::cues

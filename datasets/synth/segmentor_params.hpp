#pragma once
// The error model of the simulated 2D instance segmentor (datasets/synth/segmentor.hpp): its
// parameters with defaults and units, and their schema for preset files.
#include <string>
#include <vector>

#include "src/core/params.hpp"

namespace sot::synth {

/// Error model of the simulated segmentor (values are filled by the preset; units in comments).
/// datasets/synth/README.md ("Cameras: the simulated segmentor") gives the model in words.
struct SegmentorParams {
  // Misses: P(detect) = (1 - miss_base) * (1 - logistic((range - miss_range_mid_m) / miss_range_width_m))
  //                     * (1 - occluded^miss_occlusion_power) * (1 - exp(-(visible - min_visible_pixels) / miss_size_pixels))
  double miss_base = 0.03;             ///< P(miss) of a near, unoccluded, large object [probability]
  double miss_range_mid_m = 50.0;      ///< range at which the range term alone misses half the objects [m]
  double miss_range_width_m = 10.0;    ///< width of that logistic roll-off [m]
  double miss_occlusion_power = 2.5;   ///< occluded fraction f (1 - visible / unoccluded) misses with f^power [-]
  int min_visible_pixels = 25;         ///< objects with fewer visible pixels are never found [px]
  double miss_size_pixels = 60.0;      ///< scale of the small-object miss term [px]
  // Scores: score = logistic(bias + per_log_area * ln(visible / reference) - per_occlusion * f + N(0, noise)).
  double score_logit_bias = 2.0;             ///< logit of a reference-size unoccluded object [-]
  double score_logit_per_log_area = 0.8;     ///< logit gain per e-fold of visible pixels [-]
  double score_reference_pixels = 2000.0;    ///< reference visible size [px]
  double score_logit_per_occlusion = 2.5;    ///< logit loss of a fully occluded object [-]
  double score_logit_noise = 0.6;            ///< std of the per-detection logit noise [-]
  // Mask quality (Mask R-CNN style: a soft mask on a coarse grid over the predicted box, then
  // upsampled and thresholded; the mask never leaves its box).
  double box_jitter = 0.04;             ///< std of each box side's shift, as a fraction of the box size [-]
  int mask_grid = 28;                   ///< cells per side of the soft mask grid (Mask R-CNN: 28) [cells]
  double mask_noise = 0.12;             ///< std of the noise added to each soft mask cell [-]
  double mask_threshold = 0.5;          ///< soft -> binary threshold (MVP: 0.5) [-]
  double mask_threshold_jitter = 0.08;  ///< std of a per-instance threshold shift (growing / shrinking masks) [-]
  int boundary_px_max = 2;              ///< random erosion (negative) or dilation radius up to this [px]
  // Merged neighbours.
  double merge_probability = 0.3;       ///< P(two touching detected objects of one class give one mask) [probability]
  int merge_min_contact_px = 4;         ///< pixel pairs two objects must share along their border to touch [px]
  // False positives.
  double false_positives_per_image = 0.8;   ///< mean count per image (Poisson) [1/image]
  double false_positive_on_structure = 0.75;  ///< fraction seeded on static structures (poles, walls) [-]
  double false_positive_min_px = 12.0;      ///< smallest blob diameter [px]
  double false_positive_max_px = 140.0;     ///< largest blob diameter (log-uniform in between) [px]
  double false_positive_score_min = 0.02;   ///< false positive scores: min + (max - min) * u^2 [-]
  double false_positive_score_max = 0.40;   ///< [-]
  std::vector<std::string> false_positive_classes = {"pedestrian", "pedestrian", "car", "barrier", "traffic_cone",
                                                     "truck", "bicycle", "motorcycle"};  ///< drawn uniformly
  // Output.
  double score_threshold = 0.05;  ///< masks below this score are dropped (MVP: 0.05)
  int max_instances = 100;        ///< at most this many masks per image, best first [-]

  bool operator==(const SegmentorParams&) const = default;
};

/// The declaration of the preset's "segmentor" block (every key optional, defaults above, bounds
/// and units), read with the one parameter reader (src/core/params.hpp).
const params::Schema<SegmentorParams>& segmentor_schema();

}  // namespace sot::synth

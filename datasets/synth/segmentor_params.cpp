#include "datasets/synth/segmentor_params.hpp"

#include "datasets/nuscenes/protocol_data.hpp"

namespace sot::synth {

const params::Schema<SegmentorParams>& segmentor_schema() {
  using P = SegmentorParams;
  using params::Range;
  static const params::Schema<P> schema =
      params::Schema<P>()
          .field("miss_base", &P::miss_base, "probability", "P(miss) of a near, unoccluded, large object", Range::between(0, 1))
          .field("miss_range_mid_m", &P::miss_range_mid_m, "m", "range at which the range term alone misses half the objects", Range::between(0, 1e4))
          .field("miss_range_width_m", &P::miss_range_width_m, "m", "width of that logistic roll-off", Range::between(1e-3, 1e4))
          .field("miss_occlusion_power", &P::miss_occlusion_power, "", "an occluded fraction f misses with probability f^power", Range::between(1e-3, 100))
          .field("min_visible_pixels", &P::min_visible_pixels, "px", "objects with fewer visible pixels are never found", Range::between(0, 1 << 24))
          .field("miss_size_pixels", &P::miss_size_pixels, "px", "scale of the small-object miss term", Range::between(1e-3, 1e9))
          .field("score_logit_bias", &P::score_logit_bias, "", "score logit of a reference-size unoccluded object", Range::between(-50, 50))
          .field("score_logit_per_log_area", &P::score_logit_per_log_area, "", "logit gain per e-fold of visible pixels", Range::between(-50, 50))
          .field("score_reference_pixels", &P::score_reference_pixels, "px", "reference visible size", Range::between(1, 1e9))
          .field("score_logit_per_occlusion", &P::score_logit_per_occlusion, "", "logit loss of a fully occluded object", Range::between(-50, 50))
          .field("score_logit_noise", &P::score_logit_noise, "", "standard deviation of the per-detection logit noise", Range::between(0, 50))
          .field("box_jitter", &P::box_jitter, "box size", "standard deviation of each box side's shift", Range::between(0, 1))
          .field("mask_grid", &P::mask_grid, "cells", "cells per side of the soft mask grid (Mask R-CNN: 28)", Range::between(2, 1024))
          .field("mask_noise", &P::mask_noise, "", "standard deviation of the noise added to each soft mask cell", Range::between(0, 10))
          .field("mask_threshold", &P::mask_threshold, "", "soft -> binary mask threshold (MVP: 0.5)", Range::between(0, 1))
          .field("mask_threshold_jitter", &P::mask_threshold_jitter, "", "standard deviation of a per-instance threshold shift", Range::between(0, 1))
          .field("boundary_px_max", &P::boundary_px_max, "px", "random erosion or dilation radius up to this", Range::between(0, 50))
          .field("merge_probability", &P::merge_probability, "probability", "two touching detected objects of one class give one mask", Range::between(0, 1))
          .field("merge_min_contact_px", &P::merge_min_contact_px, "px", "pixel pairs two objects must share along their border to touch", Range::between(1, 1 << 24))
          .field("false_positives_per_image", &P::false_positives_per_image, "1/image", "mean count of false positives per image (Poisson)", Range::between(0, 100))
          .field("false_positive_on_structure", &P::false_positive_on_structure, "", "fraction seeded on static structures (poles, walls)", Range::between(0, 1))
          .field("false_positive_min_px", &P::false_positive_min_px, "px", "smallest false positive blob diameter", Range::between(1, 1e4))
          .field("false_positive_max_px", &P::false_positive_max_px, "px", "largest blob diameter (log-uniform in between)", Range::between(1, 1e4))
          .field("false_positive_score_min", &P::false_positive_score_min, "", "false positive scores: min + (max - min) * u^2", Range::between(0, 1))
          .field("false_positive_score_max", &P::false_positive_score_max, "", "", Range::between(0, 1))
          .field("false_positive_classes", &P::false_positive_classes, "", "nuImages classes of false positives, drawn uniformly",
                 [] {
                   params::Check c = params::Check::one_of(nuscenes::taxonomy().segmentor_classes);
                   c.min_size = 1;
                   return c;
                 }())
          .field("score_threshold", &P::score_threshold, "", "masks below this score are dropped (MVP: 0.05)", Range::between(0, 1))
          .field("max_instances", &P::max_instances, "", "at most this many masks per image, best first", Range::between(0, 1 << 20))
          .rule([](const P& p, const params::Value& v) {
            if (p.false_positive_min_px > p.false_positive_max_px) v.fail_at("false_positive_min_px", "is larger than false_positive_max_px");
            if (p.false_positive_score_min > p.false_positive_score_max)
              v.fail_at("false_positive_score_min", "is larger than false_positive_score_max");
          });
  return schema;
}

}  // namespace sot::synth

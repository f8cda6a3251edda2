#include "src/cues/config.hpp"

#include <algorithm>
#include <cmath>

namespace sot::cues {

const params::Schema<CueConfig>& cue_config_schema() {
  using params::Check;
  using params::Range;
  static const params::Schema<CueConfig> schema = [] {
    params::Schema<CueConfig> s;
    s.field("lambda", &CueConfig::lambda, "", "cues per mask (strategy 3), base count of strategies 1 and 2",
            Range::between(1, 100000))
        .field("strategy", &CueConfig::strategy, "", "1: near masks get more cues, 2: far masks do, 3: fixed lambda",
               Range::between(1, 3))
        .field("near_m", &CueConfig::near_m, "m", "object range where the ramp of strategies 1 and 2 starts",
               Range::at_least(0))
        .field("far_m", &CueConfig::far_m, "m", "object range where the ramp of strategies 1 and 2 ends",
               Range::above(0))
        .field("association", &CueConfig::association, "", "depth of a drawn pixel from the mask's LiDAR points",
               Check::one_of(association_names()))
        .field("k", &CueConfig::k, "", "neighbours used by the median and front associations", Range::between(1, 1000))
        .field("gate_m", &CueConfig::gate_m, "m", "robust association: least gate around the mask's median depth",
               Range::above(0))
        .field("score_threshold", &CueConfig::score_threshold, "", "masks scoring lower are ignored",
               Range::between(0, 1))
        .field("classes", &CueConfig::classes, "", "mask labels kept (empty: all)")
        .field("seed", &CueConfig::seed, "", "seed of the pixel draws (with the LiDAR sample_data token)")
        .field("min_depth_m", &CueConfig::min_depth_m, "m", "projected points need camera depth above this",
               Range::at_least(0))
        .field("margin_px", &CueConfig::margin_px, "px", "projected points keep this distance from the image edge",
               Range::between(0, 10000))
        .rule([](const CueConfig& c, const params::Value& v) {
          if (c.far_m <= c.near_m) v.fail_at("far_m", "must be greater than near_m");
        });
    return s;
  }();
  return schema;
}

CueConfig read_cue_config(const nlohmann::json& j, const std::string& file) {
  return cue_config_schema().read(j, file);
}

nlohmann::json to_json(const CueConfig& c) { return cue_config_schema().to_json(c); }

int cue_count(const CueConfig& c, double range_m) {
  if (c.strategy == 3) return c.lambda;
  // Linear ramp between near_m and far_m (0 at or before near_m, 1 at or beyond far_m).
  const double t = std::clamp((range_m - c.near_m) / (c.far_m - c.near_m), 0.0, 1.0);
  const double f = c.strategy == 1 ? 2.0 - t : 1.0 + t;
  return static_cast<int>(std::lround(f * c.lambda));
}

CueConfig with_overrides(const CueConfig& base, const CueOverrides& overrides, const std::string& where) {
  nlohmann::json j = to_json(base);
  if (overrides.lambda) j["lambda"] = *overrides.lambda;
  if (overrides.strategy) j["strategy"] = *overrides.strategy;
  if (overrides.association) j["association"] = *overrides.association;
  if (overrides.seed) j["seed"] = *overrides.seed;
  return read_cue_config(j, where);
}

}  // namespace sot::cues

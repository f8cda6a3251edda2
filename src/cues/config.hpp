#pragma once
// The parameters of the virtual-cue generator, read with the one parameter reader
// (src/core/params.hpp): unknown keys are rejected, defaults print with units and bounds.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/core/params.hpp"

namespace sot::cues {

/// How a drawn mask pixel gets its camera depth from the mask's projected LiDAR points.
inline const std::vector<std::string>& association_names() {
  static const std::vector<std::string> names{"nearest", "median", "front", "robust"};
  return names;
}

struct CueConfig {
  int lambda = 120;              ///< cues per mask of strategy 3; the base count of 1 and 2 (MVP: 50)
  int strategy = 3;              ///< 1: near masks get up to 2 lambda; 2: far masks do; 3: fixed lambda
  double near_m = 10.0;          ///< [m] object range at which strategy 1 gives 2 lambda (2 gives lambda)
  double far_m = 50.0;           ///< [m] object range at which strategy 1 gives lambda (2 gives 2 lambda)
  std::string association = "nearest";  ///< nearest | median | front | robust
  int k = 5;                     ///< neighbours used by median and front
  double gate_m = 2.0;           ///< [m] robust: least depth gate around the mask's median depth
  double score_threshold = 0.0;  ///< masks with a lower score are ignored
  std::vector<std::string> classes;  ///< mask labels kept; empty = all
  std::uint64_t seed = 0;        ///< with the LiDAR sample_data token, seeds every draw
  double min_depth_m = 0.0;      ///< [m] a projected point needs camera depth > this
  int margin_px = 0;             ///< [px] a projected point needs margin <= u < width - margin (same for v)
};

const params::Schema<CueConfig>& cue_config_schema();
/// Reads a JSON object (the whole file, or a block of it); `file` names it in errors.
CueConfig read_cue_config(const nlohmann::json& j, const std::string& file);
/// The configuration as JSON (reads back to the same struct); the cache and summaries key on it.
nlohmann::json to_json(const CueConfig& c);

/// The keys `sotbench cues` and Python's `cues()` override one by one (absent: the configuration's value).
struct CueOverrides {
  std::optional<int> lambda, strategy;
  std::optional<std::string> association;
  std::optional<std::uint64_t> seed;
};
/// `base` with the given keys replaced, read back through the schema: its checks, `where` naming
/// the input in errors.
CueConfig with_overrides(const CueConfig& base, const CueOverrides& overrides, const std::string& where);

/// Cues drawn for one mask whose LiDAR points have mean camera depth `range_m` (the paper's
/// sampling strategies; see src/cues/README.md).
int cue_count(const CueConfig& c, double range_m);

}  // namespace sot::cues

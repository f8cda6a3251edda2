#pragma once
// The paper's Fig. 1 (a) as a PNG: per tracking category, the share of annotations in each fine
// bin of points per box, raw points (red, as the paper) and raw plus virtual cues (blue), with the
// coarse bins' shares (< 50, 50-300, > 300) written in each panel.
#include <map>
#include <string>

#include "src/cues/point_stats.hpp"

namespace sot::cues {

/// PNG bytes. `with_cues` false: raw bars only. Panels in the map's order, two per row.
std::string render_points_histogram_png(const std::map<std::string, PointHistogram>& by_category, bool with_cues,
                                        const std::string& title);

}  // namespace sot::cues

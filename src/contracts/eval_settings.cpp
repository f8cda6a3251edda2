#include "src/contracts/eval_settings.hpp"

#include <cstddef>

namespace sot::contracts {

using params::Check;
using params::Range;
using params::Value;

const params::Schema<Breakdowns>& breakdowns_schema() {
  static const params::Schema<Breakdowns> s = [] {
    params::Schema<Breakdowns> b;
    b.field("range_edges", &Breakdowns::range_edges, "m", "initial-range bucket edges (increasing)", Range::between(0, 1e6))
        .field("density_edges", &Breakdowns::density_edges, "points", "GT-box point bucket edges (increasing)", Range::between(0, 1e8))
        .field("variables", &Breakdowns::variables, "", "experiment variables to break down by (empty: every one)")
        .field("static_threshold_m", &Breakdowns::static_threshold_m, "m",
               "a tracklet is static when every GT centre stays this close to its first (bird's-eye): the motion "
               "breakdown and the drift diagnostics",
               Range::between(1e-6, 1e6))
        .rule([](const Breakdowns& d, const Value& v) {
          for (std::size_t i = 1; i < d.range_edges.size(); ++i)
            if (!(d.range_edges[i] > d.range_edges[i - 1]))
              v.fail_at("range_edges[" + std::to_string(i) + "]", "edges must increase strictly");
          for (std::size_t i = 1; i < d.density_edges.size(); ++i)
            if (d.density_edges[i] <= d.density_edges[i - 1])
              v.fail_at("density_edges[" + std::to_string(i) + "]", "edges must increase strictly");
        });
    return b;
  }();
  return s;
}

void check_breakdowns(const Breakdowns& b, const std::string& file, const std::string& path) {
  // The values go through the schema's own reader: the same bounds, the same rule, the same words.
  (void)breakdowns_schema().read(Value(breakdowns_schema().to_json(b), file, path));
}

const params::Schema<ReportSettings>& report_settings_schema() {
  static const params::Schema<ReportSettings> s = [] {
    params::Schema<ReportSettings> b;
    b.field("title", &ReportSettings::title, "", "heading of report.md (empty: the engine's default)")
        .field("paper", &ReportSettings::paper, "", "the paper's numbers and our difference beside each run matched to a paper row (as --paper)")
        .field("floors", &ReportSettings::floors, "", "add the floor rows: first box kept, constant-velocity oracle of GT boxes 0 and 1")
        .field("paper_table", &ReportSettings::paper_table, "", "paper table the main table is compared with",
               Check::one_of({"table1", "table3", "table6"}));
    return b;
  }();
  return s;
}

}  // namespace sot::contracts

// The drift diagnostics in the reports (eval/drift.hpp): a Markdown section, drift.csv, the
// "drift" object of results.json and two PNG curves.
#include <sstream>

#include <nlohmann/json.hpp>

#include "eval/report.hpp"
#include "eval/report_model.hpp"

namespace sot::eval {

using namespace report;

namespace {

std::string num(double v) { return number10(v); }
std::string cell_pair(const DriftCell& s, const DriftCell& m, bool yaw) {
  const auto one = [yaw](const DriftCell& c) { return c.frames == 0 ? std::string("-") : fixed2(yaw ? c.yaw_median_deg : c.center_median_m); };
  return one(s) + " / " + one(m);
}
std::string md_label(const EvalResult& r, const DriftRun& d) {
  const RunSummary& run = r.runs[static_cast<std::size_t>(d.run)];
  const std::string label = md_escape(run.key.label());
  return run.floor ? "*" + label + "*" : label;
}

}  // namespace

std::string render_drift_markdown(const EvalResult& r) {
  const DriftReport& d = r.drift;
  std::ostringstream o;
  o << "\n## Drift: error by frame index, static and moving tracklets\n\n";
  o << "A tracklet is static when every GT centre lies within " << num(d.threshold_m)
    << " m of its first (bird's-eye): " << thousands(d.tracklets[kStatic]) << " static, "
    << thousands(d.tracklets[kMoving]) << " moving tracklets. Frames after the first; centre error as in Precision, yaw "
    << "error |predicted - GT| wrapped to 180 deg. *Along heading*: the mean signed error along the GT heading on static "
    << "tracklets (> 0: the box runs ahead of a standing object); *signed yaw*: the mean of predicted - GT there. Both stay "
    << "near 0 for a tracker that re-centres on the object.\n\n";
  o << "| Tracker | Static frames | Along heading [m] | Signed yaw [deg] | Static centre median / mean [m] | Static yaw median / "
       "mean [deg] | Moving frames | Moving centre median / mean [m] | Moving yaw median / mean [deg] |\n";
  o << "| --- | ---: | ---: | ---: | :---: | :---: | ---: | :---: | :---: |\n";
  for (const DriftRun& x : d.runs) {
    const DriftCell& s = x.all[kStatic];
    const DriftCell& m = x.all[kMoving];
    const auto pair = [](const DriftCell& c, bool yaw) {
      return c.frames == 0 ? std::string("-")
                           : yaw ? fixed2(c.yaw_median_deg) + " / " + fixed2(c.yaw_mean_deg)
                                 : fixed2(c.center_median_m) + " / " + fixed2(c.center_mean_m);
    };
    o << "| " << md_label(r, x) << " | " << thousands(s.frames) << " | "
      << (s.frames ? signed2(x.static_along_heading_mean_m) : "-") << " | "
      << (s.frames ? signed2(x.static_yaw_signed_mean_deg) : "-") << " | " << pair(s, false) << " | " << pair(s, true)
      << " | " << thousands(m.frames) << " | " << pair(m, false) << " | " << pair(m, true) << " |\n";
  }
  const std::vector<int> ks = drift_table_frames(d.max_frame);
  for (const bool yaw : {false, true}) {
    o << "\n" << (yaw ? "Median yaw error [deg]" : "Median centre error [m]")
      << " by frame index, static / moving tracklets (every index: drift.csv)\n\n| Tracker |";
    for (int k : ks) o << " " << k << " |";
    o << "\n| --- |";
    for (std::size_t i = 0; i < ks.size(); ++i) o << " :---: |";
    o << "\n";
    for (const DriftRun& x : d.runs) {
      o << "| " << md_label(r, x) << " |";
      for (int k : ks) {
        const auto kk = static_cast<std::size_t>(k);
        o << " " << cell_pair(x.by_frame[kStatic][kk], x.by_frame[kMoving][kk], yaw) << " |";
      }
      o << "\n";
    }
  }
  return o.str();
}

std::string render_drift_csv(const EvalResult& r) {
  std::ostringstream o;
  o << "# Drift diagnostics by sotbench eval (eval/drift.hpp): static = every GT centre within "
    << num(r.drift.threshold_m) << " m of the first (bird's-eye); frame 0 is the given box\n";
  o << "tracker,variant,floor,motion,frame,frames,center_median_m,center_mean_m,yaw_median_deg,yaw_mean_deg\n";
  for (const DriftRun& x : r.drift.runs) {
    const RunSummary& run = r.runs[static_cast<std::size_t>(x.run)];
    for (int m = 0; m < 2; ++m) {
      for (std::size_t k = 1; k < x.by_frame[m].size(); ++k) {
        const DriftCell& c = x.by_frame[m][k];
        if (c.frames == 0) continue;
        o << csv_field(run.key.tracker) << "," << csv_field(run.key.variant) << "," << (run.floor ? 1 : 0) << ","
          << motion_name(m) << "," << k << "," << c.frames << "," << num(c.center_median_m) << "," << num(c.center_mean_m)
          << "," << num(c.yaw_median_deg) << "," << num(c.yaw_mean_deg) << "\n";
      }
    }
  }
  return o.str();
}

nlohmann::ordered_json report::drift_json(const EvalResult& r) {
  const DriftReport& d = r.drift;
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  for (const DriftRun& x : d.runs) {
    const RunSummary& run = r.runs[static_cast<std::size_t>(x.run)];
    nlohmann::ordered_json j = {{"tracker", run.key.tracker}, {"variant", run.key.variant}, {"floor", run.floor}};
    j["static_along_heading_mean_m"] = x.static_along_heading_mean_m;
    j["static_yaw_signed_mean_deg"] = x.static_yaw_signed_mean_deg;
    for (int m = 0; m < 2; ++m) {
      const DriftCell& a = x.all[m];
      nlohmann::ordered_json frames = nlohmann::ordered_json::array(), cm = frames, cmean = frames, ym = frames, ymean = frames;
      for (std::size_t k = 0; k < x.by_frame[m].size(); ++k) {
        const DriftCell& c = x.by_frame[m][k];
        frames.push_back(c.frames);
        const auto value = [&c](double v) { return c.frames ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); };
        cm.push_back(value(c.center_median_m));
        cmean.push_back(value(c.center_mean_m));
        ym.push_back(value(c.yaw_median_deg));
        ymean.push_back(value(c.yaw_mean_deg));
      }
      j[motion_name(m)] = {{"frames", a.frames},
                           {"center_median_m", a.center_median_m},
                           {"center_mean_m", a.center_mean_m},
                           {"yaw_median_deg", a.yaw_median_deg},
                           {"yaw_mean_deg", a.yaw_mean_deg},
                           {"by_frame", {{"frames", frames},
                                         {"center_median_m", cm},
                                         {"center_mean_m", cmean},
                                         {"yaw_median_deg", ym},
                                         {"yaw_mean_deg", ymean}}}};
    }
    runs.push_back(j);
  }
  return {{"static_threshold_m", d.threshold_m},
          {"static_tracklets", d.tracklets[kStatic]},
          {"moving_tracklets", d.tracklets[kMoving]},
          {"runs", runs}};
}

std::vector<XySeries> drift_curves(const EvalResult& r, int motion) {
  std::vector<XySeries> out;
  for (const DriftRun& x : r.drift.runs) {
    XySeries s;
    s.label = r.runs[static_cast<std::size_t>(x.run)].key.label();
    for (std::size_t k = 1; k < x.by_frame[motion].size(); ++k) {
      if (x.by_frame[motion][k].frames == 0) continue;
      s.x.push_back(static_cast<double>(k));
      s.y.push_back(x.by_frame[motion][k].center_median_m);
    }
    if (!s.x.empty()) out.push_back(std::move(s));
  }
  return out;
}

}  // namespace sot::eval

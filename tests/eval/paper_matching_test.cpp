// Matching runs to the paper's rows: Table VI and Table III as main tables, paper names keyed by
// run ("tracker/variant") before tracker, Table IV through the matched row's tracker.
#include <gtest/gtest.h>

#include "eval/evaluate.hpp"
#include "eval/paper_reference.hpp"
#include "eval/report.hpp"
#include "eval/report_model.hpp"

namespace {

using namespace sot::eval;

GroundTruth make_gt(const std::vector<std::string>& categories) {
  GroundTruth gt;
  gt.categories = categories;
  for (std::size_t i = 0; i < categories.size(); ++i) {
    GtTracklet t;
    t.token = sot::make_token("inst", static_cast<int>(i));
    t.category = categories[i];
    t.initial_range = 10.0 + 40.0 * static_cast<double>(i);  // one < 30 m, one >= 30 m
    for (int f = 0; f < 4; ++f)
      t.frames.push_back({sot::make_token("smp", static_cast<int>(i) * 10 + f), sot::Box::from_yaw({1.0 * f, 0, 0}, {2, 4, 1.5}, 0.0), 40});
    gt.tracklets.push_back(std::move(t));
  }
  return gt;
}

// One record set with the runs (tracker, variant), each predicting the GT shifted by dx.
TrackRecordSet runs_of(const GroundTruth& gt, const std::vector<RunKey>& keys) {
  TrackRecordSet s;
  s.file = "runs.jsonl";
  s.runs = keys;
  for (std::size_t r = 0; r < keys.size(); ++r)
    for (const auto& t : gt.tracklets)
      for (const auto& f : t.frames) {
        TrackRecord rec;
        rec.run = static_cast<int>(r);
        rec.tracklet = t.token;
        rec.sample = f.sample_token;
        rec.box = f.box;
        rec.box.center.x() += 0.1 * static_cast<double>(r + 1);
        rec.line = static_cast<int>(s.records.size()) + 1;
        s.records.push_back(rec);
      }
  return s;
}

// The paper row shown after the ours row `label` in table `id`.
const report::DisplayRow* paper_after(const std::vector<report::DisplayTable>& tables, const std::string& id,
                                      const std::string& label, const std::string& bucket = "") {
  for (const auto& t : tables) {
    if (t.id != id) continue;
    for (std::size_t i = 0; i + 1 < t.rows.size(); ++i)
      if (t.rows[i].kind == report::RowKind::ours && t.rows[i].label == label && t.rows[i].bucket == bucket)
        return t.rows[i + 1].kind == report::RowKind::paper ? &t.rows[i + 1] : nullptr;
  }
  return nullptr;
}

TEST(PaperMatching, TableSixIsParsed) {
  const PaperTables& p = paper_tables();
  ASSERT_EQ(p.table6.size(), 2u);
  EXPECT_EQ(p.table6[1].tracker, "M2Track + virtual cues");
  EXPECT_EQ(p.table6[1].results.at("Car")->success, 58.15);
  EXPECT_EQ(p.table6[0].results.at("Car")->success, 57.22);  // Table VI's own M2Track run, not Table I's 55.85
  // The whole name wins over the name before " (" or " +".
  EXPECT_EQ(find_paper_row_named(p.table6, "M2Track + virtual cues")->tracker, "M2Track + virtual cues");
  EXPECT_EQ(find_paper_row_named(p.table6, "m2track")->tracker, "M2Track");
  EXPECT_EQ(parse_paper_main_table("table6"), PaperMainTable::table6);
  EXPECT_FALSE(parse_paper_main_table("table2").has_value());
}

TEST(PaperMatching, RunNamesBeforeTrackerNamesBeforeTheTrackersOwnName) {
  const PaperTables& p = paper_tables();
  const std::map<std::string, std::string> names = {{"lite/cues-on", "MVCTrack"}, {"lite", "Baseline (P2P, reimplemented)"}};
  EXPECT_EQ(find_paper_run_row(p, PaperMainTable::table1, "lite", "cues-on", names)->tracker, "MVCTrack");
  EXPECT_EQ(find_paper_run_row(p, PaperMainTable::table1, "lite", "cues-off", names)->tracker, "Baseline (P2P, reimplemented)");
  EXPECT_EQ(find_paper_run_row(p, PaperMainTable::table1, "M2Track", "x", names)->tracker, "M2Track");
  EXPECT_EQ(find_paper_run_row(p, PaperMainTable::table3, "lite", "cues-on", names)->results.at("Bicycle")->success, 52.16);
  EXPECT_EQ(find_paper_run_row(p, PaperMainTable::table6, "kalman", "cues-off", names), nullptr);
}

TEST(PaperMatching, TableSixRowsBesideTheMainTableAndTableFourBesideTheRanges) {
  const GroundTruth gt = make_gt({"Car", "Pedestrian"});
  const GroundTruthIndex index(gt);
  const EvalResult r = evaluate(index, {runs_of(gt, {{"m2", "cues-off"}, {"m2", "cues-on"}})}, {});
  ReportOptions o;
  o.paper_reference = true;
  o.paper_table = PaperMainTable::table6;
  o.paper_names = {{"m2/cues-on", "M2Track + virtual cues"}, {"m2", "M2Track"}};
  const auto tables = report::build_tables(r, o);
  const auto* on = paper_after(tables, "main", "m2 [cues-on]");
  ASSERT_NE(on, nullptr);
  EXPECT_EQ(on->values[0].success, 58.15);
  EXPECT_EQ(on->values[1].precision, 65.28);
  const auto* off = paper_after(tables, "main", "m2 [cues-off]");
  ASSERT_NE(off, nullptr);
  EXPECT_EQ(off->values[0].success, 57.22);
  EXPECT_FALSE(off->values.back().success.has_value());  // Table VI has no Mean
  // Table IV has M2Track (not "M2Track + virtual cues").
  const auto* range = paper_after(tables, "range", "m2 [cues-off]", "< 30 m");
  ASSERT_NE(range, nullptr);
  EXPECT_EQ(range->values[0].success, 68.73);
  EXPECT_EQ(paper_after(tables, "range", "m2 [cues-on]", "< 30 m"), nullptr);
}

TEST(PaperMatching, TableThreeGivesPedestrianAndBicycle) {
  const GroundTruth gt = make_gt({"Pedestrian", "Bicycle"});
  const GroundTruthIndex index(gt);
  const EvalResult r = evaluate(index, {runs_of(gt, {{"lite", "cues-on"}})}, {});
  ReportOptions o;
  o.paper_reference = true;
  o.paper_table = PaperMainTable::table3;
  o.paper_names = {{"lite/cues-on", "MVCTrack"}};
  const auto tables3 = report::build_tables(r, o);
  const auto* p = paper_after(tables3, "main", "lite [cues-on]");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->values[0].success, 47.34);
  EXPECT_EQ(p->values[1].success, 52.16);
  EXPECT_EQ(p->values[1].precision, 77.21);
  // The same run against Table I: Pedestrian from Table I (47.34 too), Bicycle from Table III.
  o.paper_table = PaperMainTable::table1;
  const auto tables1 = report::build_tables(r, o);
  const auto* q = paper_after(tables1, "main", "lite [cues-on]");
  ASSERT_NE(q, nullptr);
  EXPECT_EQ(q->values[1].success, 52.16);
}

}  // namespace

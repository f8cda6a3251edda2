// The evaluation settings (src/contracts/eval_settings.hpp): one schema, its defaults and its
// checks, whoever filled the values.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "src/contracts/eval_settings.hpp"
#include "src/core/error.hpp"

namespace {

using sot::InputError;
using sot::contracts::Breakdowns;
using sot::contracts::check_breakdowns;

std::string error_of(const Breakdowns& b, const std::string& path = "") {
  try {
    check_breakdowns(b, "f.json", path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(EvalSettings, DefaultsAreThePapersAndReadBackThroughTheSchema) {
  const Breakdowns d;
  EXPECT_EQ(d.range_edges, std::vector<double>{30.0});
  EXPECT_EQ(d.density_edges, (std::vector<int>{50, 300}));
  EXPECT_EQ(d.static_threshold_m, 0.5);
  EXPECT_EQ(error_of(d), "");
  const Breakdowns back = sot::contracts::breakdowns_schema().read(sot::contracts::breakdowns_schema().to_json(d), "f.json");
  EXPECT_EQ(back.range_edges, d.range_edges);
  EXPECT_EQ(back.density_edges, d.density_edges);
  EXPECT_EQ(sot::contracts::ReportSettings{}.paper_table, "table1");
}

TEST(EvalSettings, EveryBadValueIsOneErrorNamingTheKey) {
  Breakdowns b;
  b.range_edges = {30, 10};
  EXPECT_EQ(error_of(b, "breakdowns"), "f.json: breakdowns.range_edges[1]: edges must increase strictly");
  b.range_edges = {10, 10};
  EXPECT_EQ(error_of(b), "f.json: range_edges[1]: edges must increase strictly");
  b.range_edges = {std::nan("")};
  EXPECT_EQ(error_of(b), "f.json: range_edges[0]: is not a finite number");
  b.range_edges = {-5};
  EXPECT_NE(error_of(b).find("range_edges[0]: -5 is out of range"), std::string::npos) << error_of(b);
  b = {};
  b.density_edges = {300, 50};
  EXPECT_EQ(error_of(b), "f.json: density_edges[1]: edges must increase strictly");
  b = {};
  for (double bad : {0.0, -1.0, 1e300, std::nan("")}) {
    b.static_threshold_m = bad;
    EXPECT_NE(error_of(b).find("static_threshold_m: "), std::string::npos) << bad;
  }
  b = {};
  b.range_edges.clear();  // no range breakdown: allowed
  EXPECT_EQ(error_of(b), "");
}

}  // namespace

// check_tables (run by load_tables): consistent random tables pass; of several inconsistencies
// the first in file order is reported whatever the thread count (the tables are larger than one
// parallel block of 2048 records, so the parallel search really splits).
#include <gtest/gtest.h>

#include "datasets/nuscenes/tables_io.hpp"
#include "src/core/error.hpp"
#include "tests/nuscenes/tables_fixture.hpp"
#include "tests/support/input_error.hpp"

namespace sot::nuscenes {
namespace {

using testing::ScratchDir;

std::string load_error(const std::string& root, int threads) {
  LoadOptions options;
  options.threads = threads;
  return sot::testing::input_error_of([&] { load_tables(root, "v", options); });
}

TEST(TablesChecks, FirstInconsistencyInFileOrderForAnyThreadCount) {
  Tables t = testing::make_tables(11, {2, 10, 40, 0, 30});
  ASSERT_GT(t.sample_annotation.size(), 2 * 2048u);
  resolve_links(t);
  EXPECT_NO_THROW(check_tables(t));
  ScratchDir dir("checks");
  const std::size_t early = 1500, late = t.sample_annotation.size() - 10;
  t.sample_annotation[late].num_lidar_pts = -1;
  t.sample_annotation[early].num_radar_pts = -2;
  write_tables(t, dir.str(), "v");
  const std::string expected = (dir.path() / "v" / "sample_annotation.json").string() + ": token " +
                               t.sample_annotation[early].token.str() + ": field \"num_radar_pts\": negative count -2";
  for (int threads : {1, 2, 4}) EXPECT_EQ(load_error(dir.str(), threads), expected) << threads << " threads";
}

TEST(TablesChecks, ChainErrorsComeAfterRecordErrors) {
  Tables t = testing::make_tables(12);
  resolve_links(t);
  t.instance[0].nbr_annotations += 1;        // a chain error (instance table)
  t.sample_annotation.back().num_lidar_pts = -7;  // a record error (later table, later record)
  try {
    check_tables(t, "/d/v");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/d/v/sample_annotation.json");
    EXPECT_EQ(e.problem(), "negative count -7");
  }
}

}  // namespace
}  // namespace sot::nuscenes

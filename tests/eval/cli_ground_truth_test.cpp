// The ground truth as records, through the CLI: the annotation table's own boxes (translation,
// size, rotation exactly as sample_annotation.json gives them) fed to `sotbench eval` as tracker
// records score 100.00 / 100.00 on every tracklet, in both record formats, on the generated tiny
// preset (the CTest fixture tiny_dataset) and on the real nuScenes frame (tests/data/real-frame).
#include <gtest/gtest.h>

#include <map>

#include <cstdio>
#include <sstream>

#include "datasets/nuscenes/tables_io.hpp"
#include "datasets/nuscenes/tracklets.hpp"
#include "src/core/atomic_file.hpp"
#include "tests/support/real_frame_dataset.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

using namespace sot::nuscenes;

// The table's boxes as records: JSON lines or CSV, %.17g (every double round-trips).
std::string table_boxes(const Dataset& d, bool csv, long* frames) {
  const TrackletSet set = build_tracklets(d, {"all", {}}, {});
  std::string out = csv ? "tracker,tracklet_token,sample_token,x,y,z,w,l,h,qw,qx,qy,qz\n" : "";
  *frames = 0;
  std::map<sot::Token, const SampleAnnotation*> by_token;
  for (const SampleAnnotation& a : d.tables().sample_annotation) by_token[a.token] = &a;
  for (const Tracklet& t : set.tracklets) {
    for (const TrackletFrame& f : t.frames) {
      const SampleAnnotation& a = *by_token.at(f.annotation_token);
      const std::string tr = t.instance_token.str(), s = f.sample_token.str();
      char buf[1024];
      if (csv)
        std::snprintf(buf, sizeof buf, "table,%s,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", tr.c_str(),
                      s.c_str(), a.translation[0], a.translation[1], a.translation[2], a.size[0], a.size[1], a.size[2],
                      a.rotation[0], a.rotation[1], a.rotation[2], a.rotation[3]);
      else
        std::snprintf(buf, sizeof buf,
                      "{\"tracker\":\"table\",\"tracklet_token\":\"%s\",\"sample_token\":\"%s\",\"translation\":[%.17g,%.17g,%.17g],"
                      "\"size\":[%.17g,%.17g,%.17g],\"rotation\":[%.17g,%.17g,%.17g,%.17g]}\n",
                      tr.c_str(), s.c_str(), a.translation[0], a.translation[1], a.translation[2], a.size[0], a.size[1],
                      a.size[2], a.rotation[0], a.rotation[1], a.rotation[2], a.rotation[3]);
      out += buf;
      ++*frames;
    }
  }
  return out;
}

// Evaluates the table's boxes over every category and checks every tracklet row of tracklets.csv.
void expect_every_tracklet_100(const std::string& root, const std::string& version, long min_frames) {
  const Dataset d = Dataset::open(root, version);
  for (bool csv : {false, true}) {
    const sot::testing::ScratchDir dir("cli-gt");
    long frames = 0;
    const std::string records = dir / (csv ? "table.csv" : "table.jsonl");
    sot::write_file_atomically(records, table_boxes(d, csv, &frames));
    EXPECT_GE(frames, min_frames);
    const auto r = sot::testing::run_command(std::string(SOTBENCH_BINARY) + " eval --dataroot " + root + " --version " + version +
                                             " --split all --categories all --no-plots --predictions " + records +
                                             " --out " + (dir / "out"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("| Mean 100.00 / 100.00"), std::string::npos) << r.output;
    std::istringstream lines(sot::read_file(dir / "out/tracklets.csv"));
    std::string line;
    int rows = 0;
    while (std::getline(lines, line)) {
      if (line.empty() || line[0] == '#' || line.rfind("tracker,", 0) == 0) continue;
      ++rows;
      EXPECT_EQ(line.substr(line.size() - 8), ",100,100") << (csv ? "csv: " : "jsonl: ") << line;
    }
    EXPECT_GT(rows, 0);
  }
}

TEST(CliGroundTruth, TinyPresetTableBoxesScore100OnEveryTracklet) {
  expect_every_tracklet_100(SOTBENCH_TINY_ROOT, "v1.0-synth-tiny", 200);
}

TEST(CliGroundTruth, RealFrameTableBoxesScore100OnEveryTracklet) {
  const sot::testing::ScratchDir root("real-frame-gt");
  const Tables t = sot::testing::real_frame_tables();
  write_tables(t, root.str(), "v1.0-real-frame");
  sot::testing::copy_real_frame_files(root.str(), t);
  expect_every_tracklet_100(root.str(), "v1.0-real-frame", 10);
}

}  // namespace

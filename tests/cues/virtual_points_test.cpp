// Virtual points read from the MVP / MVCTrack release's files (virtual_points.hpp) on the generated
// tiny dataset: the files sotbench's export writes read back to the same cue points, bit for bit,
// and export again to the same bytes; a missing file is one error naming the scan (or no cues,
// when the source says so); rows and indices that are not the release's layout are one error
// naming the file and the row; the caches key on the file's content.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <filesystem>
#include <fstream>

#include "src/contracts/protocol.hpp"
#include "src/core/atomic_file.hpp"
#include "src/core/error.hpp"
#include "src/cues/cache.hpp"
#include "src/cues/keyframe_cues.hpp"
#include "src/cues/mvp_export.hpp"
#include "src/cues/virtual_points.hpp"
#include "tests/support/input_error.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/tiny_keyframes.hpp"

namespace {

using namespace sot;
namespace fs = std::filesystem;

const std::vector<std::string>& classes() { return contracts::protocol_names().segmentor_classes; }

cues::CueSet generated(std::size_t i) {
  const auto& t = sot::testing::tiny_keyframes();
  return cues::generate_cues(t.frames[i], t.mask_files[i], cues::CueConfig{});
}

cues::VirtualPoints files_in(const fs::path& dir) { return cues::VirtualPoints::parse("mvp:" + dir.string(), "test"); }

void write_export(const fs::path& dir, std::size_t i, const cues::CueSet& set) {
  const auto& f = sot::testing::tiny_keyframes().frames[i];
  write_file_atomically((dir / (fs::path(f.lidar_path).filename().string() + ".pkl.npy")).string(), cues::mvp_npy_bytes(f, set, classes()));
}

TEST(VirtualPoints, ParsesItsThreeSpellings) {
  EXPECT_FALSE(cues::VirtualPoints::parse("generated", "x").from_files());
  const cues::VirtualPoints mvp = cues::VirtualPoints::parse("mvp", "x");
  EXPECT_TRUE(mvp.from_files());
  EXPECT_EQ(mvp.name(), "mvp");
  sot::testing::ScratchDir dir("vp-parse");
  EXPECT_EQ(files_in(dir.path()).name(), "mvp:" + dir.path().string());
  EXPECT_EQ(sot::testing::input_error_of([] { cues::VirtualPoints::parse("mvp:", "--virtual-points"); }),
            "--virtual-points: expected a folder after \"mvp:\"");
  EXPECT_EQ(sot::testing::input_error_of([] { cues::VirtualPoints::parse("mvp:/no/such/folder", "--virtual-points"); }),
            "/no/such/folder: --virtual-points: mvp: needs the folder of the .pkl.npy virtual-point files (not found or not a folder)");
  EXPECT_EQ(sot::testing::input_error_of([] { cues::VirtualPoints::parse("MVP", "--virtual-points"); }),
            "--virtual-points: expected generated, mvp or mvp:DIR, got \"MVP\"");
}

TEST(VirtualPoints, TheDefaultFolderIsTheScansSiblingLidarTopVirtual) {
  const auto& f = sot::testing::tiny_keyframes().frames[0];
  const fs::path scan(f.lidar_path);
  EXPECT_EQ(cues::virtual_points_file(cues::VirtualPoints::parse("mvp", "x"), f),
            (scan.parent_path().parent_path() / "LIDAR_TOP_VIRTUAL" / (scan.filename().string() + ".pkl.npy")).string());
  EXPECT_EQ(cues::virtual_points_file(cues::VirtualPoints::parse("mvp", "x"), f), cues::mvp_path(SOTBENCH_TINY_ROOT, f))
      << "where the export writes";
}

TEST(VirtualPoints, ExportedFilesReadBackBitIdenticalAndExportAgainToTheSameBytes) {
  const auto& t = sot::testing::tiny_keyframes();
  sot::testing::ScratchDir dir("vp-roundtrip");
  const cues::VirtualPoints source = files_in(dir.path());
  std::size_t compared = 0;
  for (std::size_t i = 0; i < t.frames.size(); ++i) {
    const cues::CueSet original = generated(i);
    write_export(dir.path(), i, original);
    const std::optional<cues::CueSet> read = cues::read_virtual_points(t.frames[i], source);
    ASSERT_TRUE(read.has_value());
    ASSERT_EQ(read->cues.size(), original.cues.size()) << "keyframe " << i;
    ASSERT_EQ(read->foreground.size(), original.foreground.size());
    for (std::size_t c = 0; c < original.cues.size(); ++c) {
      // The generator rounds to float32 as the files do: the cue read back is the generated one, bit for bit.
      ASSERT_EQ(read->cues[c].lidar_xyz, original.cues[c].lidar_xyz) << "keyframe " << i << " cue " << c << std::setprecision(17) << " read " << read->cues[c].lidar_xyz.transpose() << " generated " << original.cues[c].lidar_xyz.transpose();
      ASSERT_EQ(read->cues[c].global_xyz, original.cues[c].global_xyz) << "keyframe " << i << " cue " << c;
      EXPECT_EQ(read->cues[c].camera, -1) << "the files do not say which camera";
      const auto& m = read->masks[static_cast<std::size_t>(read->cues[c].mask)];
      const auto& o = *std::find_if(original.masks.begin(), original.masks.end(), [&](const cues::MaskSummary& s) {
        return s.camera == original.cues[c].camera && s.mask == original.cues[c].mask;
      });
      EXPECT_EQ(m.label, o.label);
      EXPECT_EQ(m.score, o.score);
    }
    for (std::size_t p = 0; p < original.foreground.size(); ++p)
      EXPECT_EQ(read->foreground[p].scan_index, original.foreground[p].scan_index);
    EXPECT_EQ(cues::mvp_npy_bytes(t.frames[i], *read, classes()), cues::mvp_npy_bytes(t.frames[i], original, classes()))
        << "keyframe " << i << ": export -> import -> export gives the same file";
    compared += original.cues.size();
  }
  EXPECT_GT(compared, 1000u);
}

TEST(VirtualPoints, AMissingFileNamesTheScanOrGivesNoCuesWhenTheSourceSaysSo) {
  const auto& f = sot::testing::tiny_keyframes().frames[0];
  sot::testing::ScratchDir dir("vp-missing");
  cues::VirtualPoints source = files_in(dir.path());
  const std::string file = cues::virtual_points_file(source, f);
  EXPECT_EQ(sot::testing::input_error_of([&] { (void)cues::read_virtual_points(f, source); }),
            file + ": scan " + f.lidar_token.str() + " (" + fs::path(f.lidar_path).filename().string() + "): no virtual-point file for this scan");
  source.missing_none = true;
  EXPECT_FALSE(cues::read_virtual_points(f, source).has_value());
  const cues::CueSet none = cues::keyframe_cues(f, {}, masks::MaskSource{}, source, cues::CueConfig{});
  EXPECT_TRUE(none.without_file);
  EXPECT_TRUE(none.cues.empty());
}

TEST(VirtualPoints, AScoreThresholdDropsTheRowsBelowIt) {
  const auto& t = sot::testing::tiny_keyframes();
  sot::testing::ScratchDir dir("vp-score");
  std::size_t i = 0;
  while (i < t.frames.size() && generated(i).masks.size() < 2) ++i;
  ASSERT_LT(i, t.frames.size());
  const cues::CueSet original = generated(i);
  write_export(dir.path(), i, original);
  cues::VirtualPoints source = files_in(dir.path());
  std::vector<float> scores;
  for (const auto& m : original.masks) scores.push_back(m.score);
  std::sort(scores.begin(), scores.end());
  source.min_score = scores[scores.size() / 2];
  const cues::CueSet kept = *cues::read_virtual_points(t.frames[i], source);
  std::size_t expected = 0;
  for (const auto& c : original.cues) {
    const auto& m = *std::find_if(original.masks.begin(), original.masks.end(),
                                  [&](const cues::MaskSummary& s) { return s.camera == c.camera && s.mask == c.mask; });
    expected += m.score >= source.min_score;
  }
  EXPECT_EQ(kept.cues.size(), expected);
  EXPECT_LT(kept.cues.size(), original.cues.size());
  for (const auto& m : kept.masks) EXPECT_GE(m.score, source.min_score);
}

TEST(VirtualPoints, RowsOutsideTheLayoutAreOneErrorNamingTheFileAndTheRow) {
  const auto& t = sot::testing::tiny_keyframes();
  sot::testing::ScratchDir dir("vp-bad");
  const cues::VirtualPoints source = files_in(dir.path());
  const contracts::Frame& f = t.frames[0];
  const std::string file = cues::virtual_points_file(source, f);
  cues::CueSet set = generated(0);
  ASSERT_GT(set.cues.size(), 3u);
  ASSERT_FALSE(set.foreground.empty());
  // A NaN coordinate.
  cues::CueSet nan = set;
  nan.cues[2].lidar_xyz.y() = std::nan("");
  write_file_atomically(file, cues::mvp_npy_bytes(f, nan, classes()));
  EXPECT_EQ(sot::testing::input_error_of([&] { (void)cues::read_virtual_points(f, source); }),
            file + ": virtual_points row 2: column 1 is not a finite number");
  // Nine classes: 13 columns.
  std::vector<std::string> nine(classes().begin(), classes().end() - 1);
  write_file_atomically(file, cues::mvp_npy_bytes(f, set, nine));
  EXPECT_EQ(sot::testing::input_error_of([&] { (void)cues::read_virtual_points(f, source); }),
            file + ": virtual_points: expected shape (N, 14)");
  // The file of a larger scan: an index outside this one.
  write_file_atomically(file, cues::mvp_npy_bytes(f, set, classes()));
  contracts::Frame small = f;
  int largest = 0;
  for (const auto& p : set.foreground) largest = std::max(largest, p.scan_index);
  small.sensor_points.xyz.conservativeResize(3, largest);
  const std::string error = sot::testing::input_error_of([&] { (void)cues::read_virtual_points(small, source); });
  EXPECT_NE(error.find(file + ": real_points_indice["), std::string::npos) << error;
  EXPECT_NE(error.find("is outside the scan (" + std::to_string(largest) + " points): the file is not of this scan"), std::string::npos) << error;
}

TEST(VirtualPoints, TheCacheKeysOnTheFilesContent) {
  const auto& t = sot::testing::tiny_keyframes();
  sot::testing::ScratchDir dir("vp-cache"), cache_dir("vp-cache-folder");
  const cues::VirtualPoints source = files_in(dir.path());
  const cues::CueSet original = generated(1);
  write_export(dir.path(), 1, original);
  cues::CueCache cache(cache_dir.path().string());
  const cues::CueSet first = cues::keyframe_cues(t.frames[1], {}, masks::MaskSource{}, source, cues::CueConfig{}, &cache);
  const cues::CueSet again = cues::keyframe_cues(t.frames[1], {}, masks::MaskSource{}, source, cues::CueConfig{}, &cache);
  EXPECT_EQ(cache.stats().hits, 1u);
  EXPECT_EQ(cues::mvp_npy_bytes(t.frames[1], again, classes()), cues::mvp_npy_bytes(t.frames[1], first, classes()));
  // Another file under the same name: a new key, never the stale entry.
  cues::CueSet fewer = original;
  fewer.cues.resize(original.cues.size() / 2);
  write_export(dir.path(), 1, fewer);
  const cues::CueSet changed = cues::keyframe_cues(t.frames[1], {}, masks::MaskSource{}, source, cues::CueConfig{}, &cache);
  EXPECT_EQ(changed.cues.size(), fewer.cues.size());
  EXPECT_EQ(cache.stats().hits, 1u);
}

}  // namespace

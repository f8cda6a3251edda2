// The pictures of `sotbench render-tracklets`: which tracklets and frames are shown (hand-worked
// orders), and where a panel draws points and boxes (pixels at hand-computed positions).
#include <gtest/gtest.h>

#include <limits>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "eval/tracklet_pick.hpp"
#include "eval/tracklet_picture.hpp"

namespace {

using namespace sot::eval;

TEST(SpreadFrames, EvenlyFromFirstToLast) {
  EXPECT_EQ(spread_frames(10, 5), (std::vector<int>{0, 2, 5, 7, 9}));  // 9 i / 4 = 0, 2.25, 4.5, 6.75, 9
  EXPECT_EQ(spread_frames(41, 3), (std::vector<int>{0, 20, 40}));
  EXPECT_EQ(spread_frames(3, 5), (std::vector<int>{0, 1, 2}));  // every frame of a short tracklet
  EXPECT_EQ(spread_frames(5, 5), (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(spread_frames(10, 1), (std::vector<int>{9}));
  EXPECT_EQ(spread_frames(2, 2), (std::vector<int>{0, 1}));
  EXPECT_TRUE(spread_frames(0, 3).empty());
}

TEST(PickTracklets, SparseAndDifferentFirstThenLargestGapThenToken) {
  const std::vector<PickCandidate> c = {
      {"a0", 10, {50, 52}},   // sparse, differs by 2: tier 0
      {"bb", 400, {20, 80}},  // dense, differs by 60: tier 1
      {"c0", 5, {70, 70.5}},  // sparse but differs by 0.5 < 1: tier 2
      {"d0", 20, {10, 40}},   // sparse, differs by 30: tier 0
      {"aa", 300, {80, 20}},  // dense, differs by 60 (as bb): tier 1, before bb by token
  };
  EXPECT_EQ(pick_tracklets(c, 10), (std::vector<std::size_t>{3, 0, 4, 1, 2}));
  EXPECT_EQ(pick_tracklets(c, 2), (std::vector<std::size_t>{3, 0}));
  EXPECT_TRUE(pick_tracklets(c, 0).empty());
  EXPECT_DOUBLE_EQ(pick_difference(c[4]), 60.0);
}

TEST(PickTracklets, OneRunLowestSuccessFirst) {
  const std::vector<PickCandidate> c = {{"a", 100, {90}}, {"b", 100, {30}}, {"c", 10, {99.5}}};
  EXPECT_DOUBLE_EQ(pick_difference(c[1]), 70.0);
  EXPECT_EQ(pick_tracklets(c, 3), (std::vector<std::size_t>{1, 0, 2}));  // c: 0.5 < 1, not "differing"
}

TEST(PickTracklets, ARunWithoutAScoreDoesNotDiffer) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<PickCandidate> c = {{"a", 10, {nan, 50}}, {"b", 100, {40, 50}}, {"c", 10, {50, nan}}};
  EXPECT_DOUBLE_EQ(pick_difference(c[0]), 0.0);
  EXPECT_EQ(pick_tracklets(c, 3), (std::vector<std::size_t>{1, 0, 2}));
}

cv::Vec3b bgr(const Bgr& c) { return {c[0], c[1], c[2]}; }

// One panel of 200 px over +-5 m (20 px/m) around a GT box at yaw 0.3: a raw point, a cue, a
// ground point (below the drawn height band), run 0's box 2 m ahead of the GT box, run 1 without
// a record.
TEST(TrackletPicture, DrawsPointsAndBoxesWhereTheyAre) {
  const sot::Box gt = sot::Box::from_yaw({100, 200, 1}, {2, 4, 1.5}, 0.3);  // w 2, l 4, h 1.5
  const auto global = [&](double x, double y, double z) -> Eigen::Vector3d { return gt.center + gt.orientation * Eigen::Vector3d(x, y, z); };
  sot::contracts::Frame frame;
  frame.points.xyz.resize(3, 2);
  frame.points.xyz.col(0) = global(1.0, 0.5, 0.0);     // raw, inside the box -> pixel (120, 90)
  frame.points.xyz.col(1) = global(2.0, -3.0, -0.74);  // raw, 1 cm above the box's bottom: not drawn -> (140, 160)
  frame.source.assign(2, sot::contracts::PointSource::raw);
  Eigen::Matrix3Xd cue(3, 1);
  cue.col(0) = global(-1.0, -0.5, 0.2);  // cue -> pixel (80, 110)
  frame.append_cues(cue);

  TrackletPicture p;
  p.runs = {"ahead", "missing"};
  p.cue_label = "virtual cues";
  p.panels_per_row = 2;
  p.panel_px = 200;
  TrackletRow row;
  row.title = "Car 01234567";
  row.run_text = {"ahead: Success 10.0", "missing: Success 0.0"};
  row.frames = 3;
  row.half_extent_m = 5.0;
  TrackletPanel panel;
  panel.frame = 2;
  panel.gt = gt;
  panel.points = &frame;
  sot::Box ahead = gt;
  ahead.center = global(2.0, 0.0, 0.0);
  panel.runs = {ahead, std::nullopt};
  row.panels = {panel};
  p.rows = {row};

  const std::string png = render_tracklet_picture(p);
  const cv::Mat img = cv::imdecode(std::vector<unsigned char>(png.begin(), png.end()), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  const auto [width, height] = picture_size(p);
  EXPECT_EQ(img.cols, width);
  EXPECT_EQ(img.rows, height);
  const int ox = panel_origin(p, 0, 0).first, oy = panel_origin(p, 0, 0).second;  // (no structured binding: clang 14 cannot capture one)
  const auto at = [&](int x, int y) { return img.at<cv::Vec3b>(oy + y, ox + x); };
  EXPECT_EQ(at(120, 90), bgr(kRawColour));
  EXPECT_EQ(at(80, 110), bgr(kCueColour));
  EXPECT_EQ(at(140, 160), cv::Vec3b(250, 250, 250)) << "the ground point is below the height band";
  EXPECT_EQ(at(60, 100), bgr(kGtColour)) << "the GT box's rear face: local x = -2 m";
  EXPECT_EQ(at(180, 95), bgr(run_colour(0))) << "run 0's front face: local x = +4 m";
  // Run 1 has no record: no pixel of its colour below the panel's text lines.
  int missing = 0;
  for (int y = 80; y < p.panel_px; ++y)
    for (int x = 0; x < p.panel_px; ++x) missing += at(x, y) == bgr(run_colour(1));
  EXPECT_EQ(missing, 0);
  // The second column is left white.
  EXPECT_EQ(img.at<cv::Vec3b>(oy + 100, ox + p.panel_px + 6 + 100), cv::Vec3b(255, 255, 255));
}

TEST(TrackletPicture, RejectsPanelsThatDoNotMatchTheRuns) {
  sot::contracts::Frame frame;
  TrackletPicture p;
  p.runs = {"a"};
  TrackletRow row;
  TrackletPanel panel;
  panel.points = &frame;
  row.panels = {panel};  // no box for run "a"
  p.rows = {row};
  EXPECT_THROW(render_tracklet_picture(p), std::invalid_argument);
  p.rows[0].panels[0].runs = {std::nullopt};
  EXPECT_NO_THROW(render_tracklet_picture(p));
  p.rows[0].panels[0].points = nullptr;
  EXPECT_THROW(render_tracklet_picture(p), std::invalid_argument);
}

}  // namespace

#pragma once
// A bird's-eye picture of tracklets and the boxes of several runs (the paper's Fig. 3, drawn by
// `sotbench render-tracklets`): one row per tracklet, one panel per shown frame, each panel
// centred on the frame's GT box and turned so that the box heads right (+x of the box right, +y
// up). A panel draws the frame's raw LiDAR points and its virtual cues in two colours (only points
// in the GT box's height band: from 0.15 m above its bottom to 0.5 m above its top, so the ground
// does not cover the picture), the GT box, and each run's box in the run's colour with a line to
// its front face; the panel's text gives the frame, the points in the GT box (raw + cues) and each
// run's overlap with the GT box (eval/overlap.hpp, the reference mode; a box whose centre is off the
// panel says so, with its distance).
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "src/contracts/frame.hpp"
#include "src/core/box.hpp"

namespace sot::eval {

struct TrackletPanel {
  int frame = 0;                         ///< index of the frame in its tracklet
  Box gt;                                ///< the GT box (global frame)
  const contracts::Frame* points = nullptr;  ///< the frame as the cue-on run saw it (raw + cues), or raw only
  std::vector<std::optional<Box>> runs;  ///< per picture run (TrackletPicture::runs); nullopt: no record
  int raw_in_gt = 0, cues_in_gt = 0;     ///< points in the GT box (devkit rule)
};

struct TrackletRow {
  std::string title;                  ///< first line (category, token, points, ...)
  std::vector<std::string> run_text;  ///< per run, shown in the run's colour after the title
  int frames = 0;                     ///< frames in the tracklet
  double half_extent_m = 8.0;         ///< half width of the row's panels [m]
  std::vector<TrackletPanel> panels;
};

struct TrackletPicture {
  std::vector<std::string> runs;  ///< legend labels; run i is drawn in run_colour(i)
  std::string cue_label;          ///< legend text of the cues ("" = no cues drawn)
  int panels_per_row = 5;         ///< columns (a row with fewer panels leaves the rest white)
  int panel_px = 320;             ///< panel side [px]
  std::vector<TrackletRow> rows;
};

/// Colours, blue-green-red bytes (OpenCV order). Boxes and points are drawn without anti-aliasing,
/// so these exact values are in the picture.
using Bgr = std::array<unsigned char, 3>;
inline constexpr Bgr kRawColour{90, 90, 90};
inline constexpr Bgr kCueColour{230, 90, 0};
inline constexpr Bgr kGtColour{0, 0, 0};
/// The colour of run i (six, then repeated).
Bgr run_colour(std::size_t i);

/// Width and height of the picture [px].
std::pair<int, int> picture_size(const TrackletPicture& picture);
/// Index of the pixel (x, y) of panel `column` of row `row`'s top-left corner.
std::pair<int, int> panel_origin(const TrackletPicture& picture, std::size_t row, std::size_t column);

/// The picture as PNG bytes. Throws std::invalid_argument for panels_per_row or panel_px < 1, a
/// panel without points, or a panel whose runs do not match `runs`.
std::string render_tracklet_picture(const TrackletPicture& picture);

}  // namespace sot::eval

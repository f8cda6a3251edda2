#pragma once
// One PNG encoding for every picture sotbench writes (report curves, Fig. 1, Fig. 3, cue renders,
// loss curves): zlib level 9 with the default strategy, lossless, and about a tenth smaller than
// OpenCV's default for these anti-aliased plots (the committed results/ are mostly such PNGs).
#include <string>

#include <opencv2/core.hpp>

namespace sot {

/// The PNG bytes of an 8-bit image (1, 3 or 4 channels); throws std::runtime_error if OpenCV fails.
std::string encode_png(const cv::Mat& image);

}  // namespace sot

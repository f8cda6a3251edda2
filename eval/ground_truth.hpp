#pragma once
// The ground truth the engine scores against, as plain records: it does not depend on how it was
// read (the nuScenes adapter in tracklet_adapter.hpp builds it from a TrackletSet; tests build it
// by hand).
#include <cstdint>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "src/core/box.hpp"
#include "src/core/token.hpp"

namespace sot::eval {

struct GtFrame {
  Token sample_token;
  Box box;             ///< ground-truth box, global frame
  int num_points = 0;  ///< LiDAR points in the GT box (the annotation's num_lidar_pts)
  std::int64_t timestamp_us = 0;  ///< sample timestamp [us]; 0 = not known
};

struct GtTracklet {
  Token token;                ///< instance token
  std::string category;       ///< tracking category (Car, Pedestrian, ...)
  std::string scene;          ///< scene name
  double initial_range = 0;   ///< distance of the first box from the ego vehicle [m]
  std::vector<GtFrame> frames;
};

struct GroundTruth {
  std::vector<GtTracklet> tracklets;
  std::vector<std::string> categories;     ///< column order of the tables (every category evaluated)
  std::vector<std::string> protocol_lines; ///< dataset fingerprint lines as printed: version, split, rule
};

/// Flat frame numbering over all tracklets and the lookup (tracklet token, sample token) -> frame.
class GroundTruthIndex {
 public:
  /// Checks every GT box (InputError naming the tracklet and frame for a degenerate one), every
  /// category listed in gt.categories, and that no tracklet token or (tracklet, sample) repeats.
  explicit GroundTruthIndex(const GroundTruth& gt);

  const GroundTruth& gt() const { return *gt_; }
  std::size_t num_frames() const { return frame_tracklet_.size(); }
  int tracklet_of(std::size_t frame) const { return frame_tracklet_[frame]; }
  int frame_in_tracklet(std::size_t frame) const { return frame_in_tracklet_[frame]; }
  int category_of(std::size_t frame) const { return tracklet_category_[frame_tracklet_[frame]]; }
  int tracklet_category(int tracklet) const { return tracklet_category_[tracklet]; }
  std::size_t first_frame(int tracklet) const { return offsets_[tracklet]; }
  const GtFrame& frame(std::size_t f) const {
    return gt_->tracklets[frame_tracklet_[f]].frames[frame_in_tracklet_[f]];
  }
  /// Index of the tracklet, or -1.
  int find_tracklet(const Token& tracklet) const;
  /// Flat frame index, or -1 when the sample is not a frame of that tracklet.
  long find_frame(const Token& tracklet, const Token& sample) const;
  /// "tracklet <token> frame <i> (sample <token>)": how errors name a frame.
  std::string describe_frame(std::size_t frame) const;

 private:
  struct PairHash {
    std::size_t operator()(const std::pair<Token, Token>& p) const noexcept {
      return TokenHash{}(p.first) ^ (TokenHash{}(p.second) * 0x9E3779B97F4A7C15ull);
    }
  };
  const GroundTruth* gt_;
  std::vector<std::size_t> offsets_;
  std::vector<int> frame_tracklet_, frame_in_tracklet_, tracklet_category_;
  std::unordered_map<Token, int, TokenHash> tracklet_by_token_;
  std::unordered_map<std::pair<Token, Token>, long, PairHash> frame_by_tokens_;
};

}  // namespace sot::eval

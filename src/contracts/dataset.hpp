#pragma once
// The dataset contract: what a dataset gives the rest of the program. The runner, the cue
// generator's passes, training, the engine's adapter and the Python module see a dataset only
// through it; datasets/nuscenes implements it for the devkit layout, tests/support/memory_dataset.hpp
// for a few keyframes held in memory. A new dataset is one folder implementing it (or a converter
// to the devkit layout, the route the generator takes): src/contracts/README.md.
//
// - the tracklets of a selection, with their ground truth, and the protocol fingerprint;
// - a keyframe's Frame (scan, poses, cameras: no ground truth), by the keyframe handle the
//   tracklet frames carry;
// - a keyframe's annotated boxes (oracle masks, the points-per-annotation statistics) and the mask
//   label of a category;
// - the keyframes of a selection's scenes, in time order (the passes over keyframes).
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "src/contracts/frame.hpp"
#include "src/core/box.hpp"
#include "src/core/token.hpp"

namespace sot::contracts {

/// One frame of a tracklet: the dataset's keyframe it lies in and the target's ground truth there.
struct TrackletFrame {
  std::size_t keyframe = 0;    ///< the dataset's handle of the keyframe (Dataset::frame, Dataset::annotations)
  Token sample_token;          ///< the keyframe's token (the records name it)
  Token annotation_token;      ///< the target's annotation in this frame
  std::int64_t timestamp = 0;  ///< keyframe timestamp [us]
  Box gt_box;                  ///< ground-truth box, global frame
  int num_lidar_pts = 0;       ///< the annotation's own count
  double ego_distance = 0.0;   ///< |box centre - ego position at the LiDAR timestamp| [m]
};

struct Tracklet {
  Token instance_token;
  std::string category;         ///< tracking category: Car, Pedestrian, ...
  std::string category_name;    ///< the dataset's own category name, e.g. nuScenes' vehicle.car
  std::string scene_name;       ///< scene of the first annotation
  std::vector<TrackletFrame> frames;
};

struct CategoryCount {
  int tracklets = 0;
  long frames = 0;
};

/// The protocol fingerprint printed with every result.
struct ProtocolFingerprint {
  std::string version, split, rule;
  std::map<std::string, CategoryCount> per_category;  ///< only categories that were asked for
  std::vector<std::string> category_order;            ///< print order
  int total_tracklets() const;
  long total_frames() const;
  std::string to_text() const;
};

struct TrackletSet {
  std::vector<Tracklet> tracklets;  ///< ordered by category (paper order), then the dataset's instance order
  ProtocolFingerprint fingerprint;
};

/// Which scenes and categories are evaluated.
struct Selection {
  std::string split = "val";             ///< a split the dataset names, "all", or "custom"
  std::vector<std::string> scene_names;  ///< used when split == "custom"
  std::vector<std::string> categories;   ///< tracking categories; empty = all the dataset tracks
};

/// An annotated box of a keyframe.
struct AnnotatedBox {
  Token token;                    ///< the annotation
  Box box;                        ///< global frame
  std::string category;           ///< the dataset's own category name
  int num_lidar_pts = 0;
  std::string tracking_category;  ///< the protocol's tracking category of `category` ("" = none)
};

/// A keyframe of a scene with every annotation in it.
struct Keyframe {
  std::size_t keyframe = 0;  ///< the dataset's handle
  Token sample_token;
  std::int64_t timestamp = 0;
  std::vector<AnnotatedBox> boxes;
};

/// A camera image's size [pixels].
struct ImageSize {
  int width = 0;
  int height = 0;
};

class Dataset {
 public:
  virtual ~Dataset() = default;

  /// Where the dataset is (its root folder; errors and reports name it).
  virtual const std::string& root() const = 0;
  /// The protocol's tracklets of a selection. InputError for a split, scene or category the
  /// dataset does not have, naming it.
  virtual TrackletSet tracklets(const Selection& selection) const = 0;
  /// The keyframes of the named scenes, scene by scene in the given order, each in time order (a
  /// name that is not a scene has none).
  virtual std::vector<Keyframe> keyframes(const std::vector<std::string>& scene_names) const = 0;
  /// A keyframe as a tracker and the cue generator see it: the scan (read when `points`), the
  /// poses, the cameras. InputError naming the file and the record for a missing or corrupt one.
  virtual Frame frame(std::size_t keyframe, bool points) const = 0;
  /// Every annotated box of a keyframe, with its errors (a box that is not a box) as InputErrors.
  virtual std::vector<AnnotatedBox> annotations(std::size_t keyframe) const = 0;
  /// The mask label (segmentor class) of one of the dataset's categories, "" when it has none.
  virtual std::string mask_label(const std::string& category) const = 0;
  /// The keyframe of a sample token. InputError naming where the dataset's keyframes are listed
  /// for a token it does not hold.
  virtual std::size_t keyframe_of(const Token& sample_token) const = 0;
  /// The smallest camera image of the dataset (by area); {0, 0} when it has no camera. Masks are
  /// scaled down to a cue variant's resolution, never up, so a larger one is refused before a run.
  virtual ImageSize smallest_camera_image() const = 0;
};

/// The tracker's initialisation: frame 0's box of the tracklet (`first` of the OPE protocol).
FirstBox first_box(const Tracklet& tracklet);

}  // namespace sot::contracts

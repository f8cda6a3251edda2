#pragma once
// Virtual points read from files instead of generated: the files the MVP / MVCTrack releases
// computed for every LiDAR scan, `samples/LIDAR_TOP_VIRTUAL/<scan file name>.pkl.npy` (the layout
// mvp_export.hpp writes; read by the safe reader src/core/npy_dict.hpp), as a keyframe's CueSet.
//
// A file row becomes a cue at its x, y, z (lidar frame; moved to the global frame by the scan's
// pose). The rows of one (class, score) pair form one "mask" of camera -1 (the files do not say which
// camera or mask a point came from), so the set keeps each row's class and score and exports back
// to the same file. `real_points` are the scan's own foreground points (`real_points_indice`): their
// indices are checked against the scan and kept as the set's foreground, never appended to the
// points a tracker sees (the frame already holds them; see src/cues/README.md).
#include <optional>
#include <string>
#include <vector>

#include "src/contracts/frame.hpp"
#include "src/core/content_hash.hpp"
#include "src/cues/generator.hpp"

namespace sot::cues {

struct VirtualPoints {
  enum class Kind { generated, files };
  Kind kind = Kind::generated;
  std::string folder;         ///< files: the folder of the .pkl.npy files ("" = each scan's sibling LIDAR_TOP_VIRTUAL)
  bool missing_none = false;  ///< files: a keyframe without a file has no cues (counted) instead of an error
  double min_score = 0.0;     ///< files: rows whose score is lower are dropped (0: keep all, as the release does)

  bool from_files() const { return kind == Kind::files; }
  /// Its spelling: "generated", "mvp" or "mvp:DIR" (records' vars, reports, cache keys).
  std::string name() const;
  /// "generated", "mvp" or "mvp:DIR" (an empty DIR, or one that is not a folder, is an InputError
  /// naming `where`).
  static VirtualPoints parse(const std::string& text, const std::string& where);
};

/// The file of a frame's scan: `<folder>/<scan file name>.pkl.npy`, or with the default folder the
/// scan's sibling `LIDAR_TOP_VIRTUAL` folder (`<dataroot>/samples/LIDAR_TOP_VIRTUAL/` in the devkit layout).
std::string virtual_points_file(const VirtualPoints& source, const contracts::Frame& frame);

/// The keyframe's cues from its file (the one-hot's classes: the protocol's segmentor classes,
/// contracts::protocol_names()). nullopt when
/// the file does not exist and `missing_none`; every other problem (no file, a file that is not
/// the release's layout, a row with a NaN, a one-hot with more than one class or a value other
/// than 0 and 1, an index outside the scan) is one InputError naming the file, and the row.
std::optional<CueSet> read_virtual_points(const contracts::Frame& frame, const VirtualPoints& source);

/// A hash of what read_virtual_points' result depends on: the source's settings and the file's
/// bytes (or that it is missing). The caches key on it.
Hash128 virtual_points_fingerprint(const contracts::Frame& frame, const VirtualPoints& source);

}  // namespace sot::cues

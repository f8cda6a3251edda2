#pragma once
// The file the MVCTrack release's tracker reads for one LiDAR scan (PROTOCOL.md section 5):
// `samples/LIDAR_TOP_VIRTUAL/<scan name>.pcd.bin.pkl.npy`, what np.save writes for a dict, so
// `np.load(path, allow_pickle=True).item()` gives
//   virtual_points      float32 (M, 14): x, y, z (lidar frame), one-hot of the mask label over the
//                       10 classes, mask score;
//   real_points         float32 (K, 15): x, y, z, intensity of each foreground raw point, one-hot
//                       of its mask's label, score;
//   real_points_indice  int64 (K,): the scan column of each foreground point.
// The .npy holds a 0-d object array, pickled (protocol 3) as numpy 1.x pickles it.
#include <string>
#include <vector>

#include "src/contracts/frame.hpp"
#include "src/cues/generator.hpp"

namespace sot::cues {

/// The bytes of the .npy file. `classes` are the one-hot's classes in order (the 10 nuImages
/// classes); a label outside them gets an all-zero one-hot.
std::string mvp_npy_bytes(const contracts::Frame& frame, const CueSet& cues, const std::vector<std::string>& classes);

/// "<dataroot>/samples/LIDAR_TOP_VIRTUAL/<file name of the scan>.pkl.npy".
std::string mvp_path(const std::string& dataroot, const contracts::Frame& frame);

/// Writes mvp_npy_bytes atomically to mvp_path (creating the folder).
void write_mvp_file(const std::string& dataroot, const contracts::Frame& frame, const CueSet& cues,
                    const std::vector<std::string>& classes);

}  // namespace sot::cues

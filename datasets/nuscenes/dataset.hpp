#pragma once
// One opened nuScenes version: its tables with resolved links, plus the lookups every frame needs
// (channel of a sample_data, its sensor->ego and ego->global transforms, the keyframe of a
// sample for a channel: the devkit's sample.data[channel]).
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "datasets/nuscenes/records.hpp"
#include "datasets/nuscenes/tables_io.hpp"
#include "src/contracts/dataset.hpp"
#include "src/core/point_cloud.hpp"
#include "src/core/transform.hpp"

namespace sot::nuscenes {

inline constexpr std::string_view kLidarChannel = "LIDAR_TOP";
// The camera channels and their order (ids 0-5) come from the taxonomy: taxonomy().camera_channels.

/// Implements the dataset contract (src/contracts/dataset.hpp): a keyframe is a sample, its handle
/// the sample's index (dataset_contract.cpp).
class Dataset : public contracts::Dataset {
 public:
  /// Loads `<dataroot>/<version>/` (see load_tables for the errors).
  static Dataset open(const std::string& dataroot, const std::string& version, const LoadOptions& options = {});
  /// Wraps tables whose links are resolved (resolve_links).
  Dataset(std::string dataroot, std::string version, Tables tables);

  const Tables& tables() const { return tables_; }
  const std::string& dataroot() const { return dataroot_; }
  const std::string& version() const { return version_; }

  /// Channel name of a sample_data (through calibrated_sensor -> sensor).
  const std::string& channel(Index sample_data) const;
  Transform sensor2ego(Index sample_data) const;
  Transform ego2global(Index sample_data) const;
  /// Path of a table file, `<dataroot>/<version>/<table>.json`, for error messages.
  std::string table_path(std::string_view table) const;
  /// Absolute path of a sample_data's file.
  std::string path(Index sample_data) const;
  /// The keyframe sample_data of `sample` for `channel`, or kNone (devkit sample.data[channel]).
  Index keyframe(Index sample, std::string_view channel) const;
  /// Index of a scene by name, or kNone.
  Index scene_by_name(std::string_view name) const;
  /// The sample_annotations of `sample`, in table order.
  const std::vector<Index>& sample_annotations(Index sample) const { return annotations_.at(static_cast<std::size_t>(sample)); }

  /// A LiDAR keyframe's points moved sensor -> ego -> global (xyz; intensity and ring kept).
  /// Throws InputError naming the file and the sample_data token for a missing or corrupt file.
  PointCloud load_lidar_global(Index sample_data) const;

  // The dataset contract.
  const std::string& root() const override { return dataroot_; }
  contracts::TrackletSet tracklets(const contracts::Selection& selection) const override;
  std::vector<contracts::Keyframe> keyframes(const std::vector<std::string>& scene_names) const override;
  contracts::Frame frame(std::size_t keyframe, bool points) const override;
  std::vector<contracts::AnnotatedBox> annotations(std::size_t keyframe) const override;
  std::string mask_label(const std::string& category) const override;
  std::size_t keyframe_of(const Token& sample_token) const override;
  contracts::ImageSize smallest_camera_image() const override;

 private:
  std::string dataroot_, version_;
  Tables tables_;
  std::vector<std::string> channels_;          ///< distinct channel names
  std::vector<std::int16_t> sd_channel_;       ///< per sample_data: index into channels_
  std::vector<Index> keyframes_;               ///< per sample x channel: keyframe sample_data
  std::vector<std::vector<Index>> annotations_;  ///< per sample: its sample_annotations
};

}  // namespace sot::nuscenes

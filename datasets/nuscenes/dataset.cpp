#include "datasets/nuscenes/dataset.hpp"

#include <algorithm>
#include <filesystem>

#include "src/core/error.hpp"

namespace sot::nuscenes {

Dataset Dataset::open(const std::string& dataroot, const std::string& version, const LoadOptions& options) {
  return Dataset(dataroot, version, load_tables(dataroot, version, options));
}

Dataset::Dataset(std::string dataroot, std::string version, Tables tables)
    : dataroot_(std::move(dataroot)), version_(std::move(version)), tables_(std::move(tables)) {
  // Channel of every calibrated_sensor, then of every sample_data.
  std::vector<std::int16_t> calib_channel(tables_.calibrated_sensor.size(), -1);
  for (std::size_t c = 0; c < tables_.calibrated_sensor.size(); ++c) {
    const Index s = tables_.calibrated_sensor[c].sensor_index;
    if (s == kNone) continue;
    const std::string& name = tables_.sensor[static_cast<std::size_t>(s)].channel;
    auto it = std::find(channels_.begin(), channels_.end(), name);
    if (it == channels_.end()) it = channels_.insert(channels_.end(), name);
    calib_channel[c] = static_cast<std::int16_t>(it - channels_.begin());
  }
  const std::size_t nch = channels_.size();
  sd_channel_.assign(tables_.sample_data.size(), -1);
  keyframes_.assign(tables_.sample.size() * nch, kNone);
  for (std::size_t i = 0; i < tables_.sample_data.size(); ++i) {
    const SampleData& sd = tables_.sample_data[i];
    if (sd.calibrated_sensor_index == kNone) continue;
    const std::int16_t ch = calib_channel[static_cast<std::size_t>(sd.calibrated_sensor_index)];
    sd_channel_[i] = ch;
    // The devkit fills sample.data[channel] from keyframe sample_data only.
    if (sd.is_key_frame && sd.sample_index != kNone && ch >= 0) {
      keyframes_[static_cast<std::size_t>(sd.sample_index) * nch + static_cast<std::size_t>(ch)] = static_cast<Index>(i);
    }
  }
  annotations_.resize(tables_.sample.size());
  for (std::size_t a = 0; a < tables_.sample_annotation.size(); ++a)
    if (tables_.sample_annotation[a].sample_index != kNone)
      annotations_[static_cast<std::size_t>(tables_.sample_annotation[a].sample_index)].push_back(static_cast<Index>(a));
}

const std::string& Dataset::channel(Index sample_data) const {
  static const std::string kUnknown;
  const std::int16_t ch = sd_channel_.at(static_cast<std::size_t>(sample_data));
  return ch < 0 ? kUnknown : channels_[static_cast<std::size_t>(ch)];
}

Transform Dataset::sensor2ego(Index sample_data) const {
  const SampleData& sd = tables_.sample_data.at(static_cast<std::size_t>(sample_data));
  const CalibratedSensor& cs = tables_.calibrated_sensor.at(static_cast<std::size_t>(sd.calibrated_sensor_index));
  return make_transform(cs.translation, cs.rotation);
}

Transform Dataset::ego2global(Index sample_data) const {
  const SampleData& sd = tables_.sample_data.at(static_cast<std::size_t>(sample_data));
  const EgoPose& ep = tables_.ego_pose.at(static_cast<std::size_t>(sd.ego_pose_index));
  return make_transform(ep.translation, ep.rotation);
}

std::string Dataset::table_path(std::string_view table) const {
  std::filesystem::path p(dataroot_);
  return (p / version_ / (std::string(table) + ".json")).string();
}

std::string Dataset::path(Index sample_data) const {
  const std::string f = tables_.sample_data.at(static_cast<std::size_t>(sample_data)).filename.str();
  if (dataroot_.empty()) return f;
  return dataroot_.back() == '/' ? dataroot_ + f : dataroot_ + "/" + f;
}

Index Dataset::keyframe(Index sample, std::string_view channel) const {
  const auto it = std::find(channels_.begin(), channels_.end(), channel);
  if (it == channels_.end() || sample < 0 || static_cast<std::size_t>(sample) >= tables_.sample.size()) return kNone;
  return keyframes_[static_cast<std::size_t>(sample) * channels_.size() + static_cast<std::size_t>(it - channels_.begin())];
}

Index Dataset::scene_by_name(std::string_view name) const {
  for (std::size_t i = 0; i < tables_.scene.size(); ++i) {
    if (tables_.scene[i].name == name) return static_cast<Index>(i);
  }
  return kNone;
}

PointCloud Dataset::load_lidar_global(Index sample_data) const {
  const std::string file = path(sample_data);
  try {
    // sensor -> ego (calibrated_sensor) -> global (this sample_data's own ego_pose).
    return read_pcd_bin(file).transformed(sensor_to_global(ego2global(sample_data), sensor2ego(sample_data)));
  } catch (const InputError& e) {
    throw InputError(file, "sample_data " + tables_.sample_data[static_cast<std::size_t>(sample_data)].token.str() +
                               (e.where().empty() ? "" : ", " + e.where()),
                     e.problem());
  }
}

}  // namespace sot::nuscenes

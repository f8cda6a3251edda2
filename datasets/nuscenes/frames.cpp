#include "datasets/nuscenes/frames.hpp"

#include "datasets/nuscenes/protocol_data.hpp"
#include "src/core/error.hpp"
#include "src/masks/mask_file.hpp"

namespace sot::nuscenes {

contracts::Frame make_frame(const Dataset& dataset, const KeyframeRefs& frame, const FrameOptions& options) {
  const Tables& t = dataset.tables();
  const SampleData& lidar = t.sample_data[static_cast<std::size_t>(frame.lidar)];
  contracts::Frame out;
  out.sample_token = frame.sample_token;
  out.lidar_token = lidar.token;
  out.timestamp = lidar.timestamp;
  out.lidar_path = dataset.path(frame.lidar);
  out.lidar2ego = dataset.sensor2ego(frame.lidar);
  out.ego2global = dataset.ego2global(frame.lidar);
  if (options.load_points) {
    try {
      contracts::set_raw_points(out, read_pcd_bin(out.lidar_path));
    } catch (const InputError& e) {
      throw InputError(out.lidar_path, "sample_data " + lidar.token.str() + (e.where().empty() ? "" : ", " + e.where()),
                       e.problem());
    }
  }
  const std::vector<std::string>& channels = taxonomy().camera_channels;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const Index sd_index = frame.cameras[c];
    if (sd_index == kNone) continue;
    const SampleData& sd = t.sample_data[static_cast<std::size_t>(sd_index)];
    const CalibratedSensor& cs = t.calibrated_sensor[static_cast<std::size_t>(sd.calibrated_sensor_index)];
    if (!cs.camera_intrinsic)
      throw InputError("calibrated_sensor.json", "token " + cs.token.str(),
                       "camera " + channels[c] + " has no camera_intrinsic");
    contracts::CameraView cam;
    cam.channel = channels[c];
    cam.sample_data_token = sd.token;
    cam.timestamp = sd.timestamp;
    cam.intrinsic = *cs.camera_intrinsic;
    cam.sensor2ego = dataset.sensor2ego(sd_index);
    cam.ego2global = dataset.ego2global(sd_index);
    cam.width = sd.width;
    cam.height = sd.height;
    cam.image_path = dataset.path(sd_index);
    const std::string mask = masks::mask_path_for(sd.filename.str());
    const std::string& root = dataset.dataroot();
    cam.mask_path = root.empty() ? mask : root.back() == '/' ? root + mask : root + "/" + mask;
    out.cameras.push_back(std::move(cam));
  }
  return out;
}

}  // namespace sot::nuscenes

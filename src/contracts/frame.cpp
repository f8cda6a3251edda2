#include "src/contracts/frame.hpp"

#include <algorithm>

namespace sot::contracts {

std::size_t Frame::num_cues() const {
  return static_cast<std::size_t>(std::count(source.begin(), source.end(), PointSource::cue));
}

void Frame::append_cues(const Eigen::Matrix3Xd& global_xyz) {
  PointCloud cues;
  cues.xyz = global_xyz;
  points.append(cues);
  source.resize(static_cast<std::size_t>(points.size()), PointSource::cue);
}

Hash128 frame_inputs_hash(const Frame& frame) {
  ContentHash h;
  h.add_string(frame.sample_token.str()).add_string(frame.lidar_token.str()).add_u64(static_cast<std::uint64_t>(frame.timestamp));
  h.add_matrix(frame.lidar2ego.matrix()).add_matrix(frame.ego2global.matrix());
  h.add_u64(frame.cameras.size());
  for (const CameraView& cam : frame.cameras) {
    h.add_string(cam.channel).add_string(cam.sample_data_token.str()).add_u64(static_cast<std::uint64_t>(cam.timestamp));
    h.add_matrix(cam.intrinsic).add_matrix(cam.sensor2ego.matrix()).add_matrix(cam.ego2global.matrix());
    h.add_u64(static_cast<std::uint64_t>(cam.width)).add_u64(static_cast<std::uint64_t>(cam.height));
  }
  return h.digest();
}

void set_raw_points(Frame& frame, PointCloud raw_sensor_frame) {
  frame.points = raw_sensor_frame.transformed(frame.lidar2global());
  frame.sensor_points = std::move(raw_sensor_frame);
  frame.source.assign(static_cast<std::size_t>(frame.points.size()), PointSource::raw);
}

}  // namespace sot::contracts

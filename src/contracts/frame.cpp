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

void set_raw_points(Frame& frame, PointCloud raw_sensor_frame) {
  frame.points = raw_sensor_frame.transformed(frame.lidar2global());
  frame.sensor_points = std::move(raw_sensor_frame);
  frame.source.assign(static_cast<std::size_t>(frame.points.size()), PointSource::raw);
}

}  // namespace sot::contracts

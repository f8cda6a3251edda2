#include "src/masks/oracle_masks.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <opencv2/imgproc.hpp>

#include "src/contracts/camera_model.hpp"

namespace sot::masks {

std::vector<MaskFile> oracle_masks(const contracts::Frame& frame, const std::vector<OracleBox>& boxes, int width,
                                          int height) {
  const Transform global2lidar = frame.lidar2global().inverse();
  std::vector<double> range(boxes.size());
  for (std::size_t b = 0; b < boxes.size(); ++b) range[b] = (global2lidar * boxes[b].box.center).norm();
  std::vector<std::size_t> near_first(boxes.size());
  std::iota(near_first.begin(), near_first.end(), 0);
  std::stable_sort(near_first.begin(), near_first.end(), [&](std::size_t a, std::size_t b) { return range[a] < range[b]; });

  std::vector<MaskFile> out;
  constexpr int kShift = 8;  // sub-pixel vertices for fillConvexPoly
  for (const contracts::CameraView& view : frame.cameras) {
    const contracts::CameraModel camera = contracts::CameraModel::of(frame, view, width, height);
    MaskFile file;
    file.sample_data_token = view.sample_data_token.str();
    file.width = camera.width;
    file.height = camera.height;
    cv::Mat1i owner(camera.height, camera.width, -1);
    std::vector<cv::Rect> rects(boxes.size());
    const cv::Rect image(0, 0, camera.width, camera.height);
    // Far boxes first, so nearer ones overwrite them.
    for (auto it = near_first.rbegin(); it != near_first.rend(); ++it) {
      const std::size_t b = *it;
      std::vector<cv::Point2f> uv;
      bool in_front = true;
      for (const Eigen::Vector3d& corner : boxes[b].box.corners()) {
        const Eigen::Vector3d p = camera.project(global2lidar * corner);
        if (!(p.z() > 0.1)) {
          in_front = false;
          break;
        }
        uv.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
      }
      if (!in_front) continue;
      std::vector<cv::Point2f> hull;
      cv::convexHull(uv, hull);
      const cv::Rect tight = cv::boundingRect(hull);
      const cv::Rect r = cv::Rect(tight.x - 1, tight.y - 1, tight.width + 2, tight.height + 2) & image;
      if (r.empty()) continue;
      std::vector<cv::Point> fixed;
      for (const auto& q : hull)
        fixed.emplace_back(static_cast<int>(std::lround(q.x * (1 << kShift))), static_cast<int>(std::lround(q.y * (1 << kShift))));
      cv::fillConvexPoly(owner, fixed, cv::Scalar(static_cast<int>(b)), cv::LINE_8, kShift);
      rects[b] = r;
    }
    for (const std::size_t b : near_first) {
      if (rects[b].empty()) continue;
      const cv::Rect& r = rects[b];
      cv::Mat1b roi;
      cv::compare(owner(r), cv::Scalar(static_cast<double>(b)), roi, cv::CMP_EQ);
      roi /= 255;
      if (cv::countNonZero(roi) == 0) continue;
      MaskInstance inst;
      inst.label = boxes[b].label;
      inst.score = 1.0f;
      inst.annotation = boxes[b].annotation;
      inst.rle = encode_roi(roi, r.x, r.y, camera.height, camera.width);
      inst.box_xyxy = box_of(inst.rle);
      file.instances.push_back(std::move(inst));
    }
    out.push_back(std::move(file));
  }
  return out;
}

}  // namespace sot::masks

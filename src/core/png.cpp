#include "src/core/png.hpp"

#include <stdexcept>
#include <vector>

#include <opencv2/imgcodecs.hpp>

namespace sot {

std::string encode_png(const cv::Mat& image) {
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", image, png, {cv::IMWRITE_PNG_COMPRESSION, 9, cv::IMWRITE_PNG_STRATEGY, cv::IMWRITE_PNG_STRATEGY_DEFAULT}))
    throw std::runtime_error("PNG encoding failed");
  return {png.begin(), png.end()};
}

}  // namespace sot

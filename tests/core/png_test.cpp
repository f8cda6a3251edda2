// encode_png: lossless for the image types sotbench writes.
#include <gtest/gtest.h>

#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "src/core/png.hpp"

namespace {

TEST(EncodePng, DecodesToTheSamePixels) {
  for (const int type : {CV_8UC1, CV_8UC3, CV_8UC4}) {
    cv::Mat image(37, 53, type, cv::Scalar::all(255));
    cv::line(image, {0, 0}, {52, 36}, cv::Scalar(10, 120, 230, 255), 3, cv::LINE_AA);
    cv::putText(image, "Success", {2, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0, 128), 1, cv::LINE_AA);
    const std::string png = sot::encode_png(image);
    ASSERT_GT(png.size(), 8u);
    EXPECT_EQ(png.substr(1, 3), "PNG");
    const cv::Mat back = cv::imdecode(std::vector<unsigned char>(png.begin(), png.end()), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(back.type(), image.type());
    EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0) << "type " << type;
  }
}

}  // namespace

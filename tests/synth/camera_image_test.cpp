// Images of rendered views: JPEG written and decodable at the image size, overlays drawn in the
// class colour, bad requests rejected.
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "datasets/synth/image_writer.hpp"
#include "src/core/error.hpp"
#include "tests/support/scratch_dir.hpp"

namespace sot::synth {
namespace {

RenderCamera small_camera() {
  RenderCamera cam;
  cam.width = 160;
  cam.height = 90;
  cam.intrinsic << 126.6, 0, 80, 0, 126.6, 45, 0, 0, 1;
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, -1, 0);
  R.col(1) = Eigen::Vector3d(0, 0, -1);
  R.col(2) = Eigen::Vector3d(1, 0, 0);
  cam.cam2global = Transform::Identity();
  cam.cam2global.linear() = R;
  cam.cam2global.translation() = Eigen::Vector3d(0, 0, 1.5);
  return cam;
}

WorldSnapshot one_red_box() {
  WorldSnapshot w;
  Primitive p;
  p.pose = Transform::Identity();
  p.pose.translation() = Eigen::Vector3d(10, 0, 1);
  p.half_extents = Eigen::Vector3d(1, 1, 1);
  p.object = 0;
  p.color[0] = 0, p.color[1] = 0, p.color[2] = 255;  // BGR red
  w.primitives.push_back(p);
  return w;
}

// One scratch folder for the test program, removed at exit.
std::string temp_path(const std::string& name) {
  static const sot::testing::ScratchDir dir("camera-image");
  return dir / name;
}

TEST(CameraImage, ShadedJpegHasSkyGroundAndTheObject) {
  const RenderedView v = render_view(small_camera(), one_red_box(), 1);
  const cv::Mat3b img = shade_view(v);
  ASSERT_EQ(img.size(), cv::Size(160, 90));
  const cv::Vec3b sky = img(2, 80), ground = img(85, 80), box = img(45, 80);
  EXPECT_GT(sky[0], sky[2]);     // blue sky
  EXPECT_GT(box[2], 2 * box[0]);  // red box, shaded
  EXPECT_NEAR(ground[0], ground[2], 20);  // grey ground
  const std::string path = temp_path("view.jpg");
  ImageOptions opt;
  opt.jpeg_quality = 80;
  write_view_jpeg(path, v, opt);
  const cv::Mat back = cv::imread(path);
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(back.size(), cv::Size(160, 90));
  EXPECT_LT(cv::norm(back, img, cv::NORM_L1) / (160.0 * 90 * 3), 6.0);  // JPEG stays close
}

TEST(CameraImage, OverlayOutlinesMasksInTheirClassColour) {
  const cv::Mat3b img(90, 160, cv::Vec3b(0, 0, 0));
  masks::MaskFile mf;
  mf.width = 160;
  mf.height = 90;
  cv::Mat1b m(90, 160, std::uint8_t{0});
  m(cv::Rect(40, 30, 50, 30)) = 1;
  mf.instances.push_back({"pedestrian", 0.7f, {40, 30, 90, 60}, masks::encode(m), ""});
  const cv::Mat3b out = draw_overlay(img, mf, {{cv::Point2f(150, 80), cv::Scalar(0, 255, 0), 2}});
  const cv::Scalar red = class_color("pedestrian");
  EXPECT_EQ(out(45, 40), cv::Vec3b(static_cast<uchar>(red[0]), static_cast<uchar>(red[1]), static_cast<uchar>(red[2])));  // outline
  EXPECT_GT(out(45, 65)[2], 0);                   // tint inside
  EXPECT_EQ(out(10, 10), cv::Vec3b(0, 0, 0));     // untouched outside
  EXPECT_EQ(out(80, 150), cv::Vec3b(0, 255, 0));  // the point
  EXPECT_EQ(img(45, 40), cv::Vec3b(0, 0, 0));     // input unchanged
}

TEST(CameraImage, BadRequests) {
  RenderOptions lean;
  lean.appearance = false;
  const RenderedView v = render_view(small_camera(), one_red_box(), 1, lean);
  EXPECT_THROW(shade_view(v), std::invalid_argument);
  const std::string path = temp_path("view.bmp");
  try {
    write_image(path, cv::Mat3b(4, 4), {});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": unknown image extension \".bmp\" (expected .jpg, .jpeg or .png)");
  }
}

}  // namespace
}  // namespace sot::synth

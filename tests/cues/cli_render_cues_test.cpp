// `sotbench render-cues` on the real nuScenes keyframe (tests/data/real-frame) with oracle masks.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "datasets/nuscenes/tables_io.hpp"
#include "tests/support/real_frame_dataset.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

using namespace sot;

class RealFrameCues : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new sot::testing::ScratchDir("real-frame-render-cues");
    const nuscenes::Tables t = sot::testing::real_frame_tables();
    nuscenes::write_tables(t, root(), "v1.0-real-frame");  // the dataset beside the pictures: no command writes into its dataset
    sot::testing::copy_real_frame_files(root(), t);
  }
  static void TearDownTestSuite() { delete scratch_; }
  static inline sot::testing::ScratchDir* scratch_ = nullptr;
  static std::string root() { return *scratch_ / "data"; }
};

// render-cues on the real frame: both images written, a bad camera is one error line with exit 2.
// SOTBENCH_KEEP_RENDER=1 keeps the scratch folder (the README's pictures come from it).
TEST_F(RealFrameCues, RenderCuesWritesTheImages) {
  const std::string img = scratch_->str() + "/cues_front.jpg", bev = scratch_->str() + "/cues_bev.png";
  const std::string cmd = std::string(SOTBENCH_BINARY) + " render-cues --dataroot " + root() +
                          " --version v1.0-real-frame --scene scene-0061 --masks oracle";
  const auto r = sot::testing::run_command(cmd + " --image " + img + " --bev " + bev);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_GT(std::filesystem::file_size(img), 10000u);
  EXPECT_GT(std::filesystem::file_size(bev), 1000u);
  const auto bad = sot::testing::run_command(cmd + " --camera CAM_SIDE --image " + img);
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("CAM_SIDE"), std::string::npos) << bad.output;
  // --colour: every mode draws, and the association and source colourings differ from the camera one.
  std::vector<cv::Mat> drawn;
  for (const std::string mode : {"camera", "association", "source"}) {
    const std::string out = scratch_->str() + "/bev_" + mode + ".png";
    const auto c = sot::testing::run_command(cmd + " --colour " + mode + " --bev " + out);
    ASSERT_EQ(c.exit_code, 0) << c.output;
    drawn.push_back(cv::imread(out, cv::IMREAD_COLOR));
    ASSERT_FALSE(drawn.back().empty()) << mode;
  }
  EXPECT_EQ(cv::norm(drawn[0], cv::imread(bev, cv::IMREAD_COLOR)), 0.0) << "camera is the default";
  EXPECT_GT(cv::norm(drawn[0], drawn[1]), 0.0);
  EXPECT_GT(cv::norm(drawn[0], drawn[2]), 0.0);
  EXPECT_GT(cv::norm(drawn[1], drawn[2]), 0.0);
  if (std::getenv("SOTBENCH_KEEP_RENDER") != nullptr) {
    scratch_->keep();
    std::cout << "kept " << scratch_->str() << "\n";
  }
}

}  // namespace

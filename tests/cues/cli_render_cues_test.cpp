// `sotbench render-cues` on the real nuScenes keyframe (tests/data/real-frame) with oracle masks.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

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
    nuscenes::write_tables(t, scratch_->str(), "v1.0-real-frame");
    sot::testing::copy_real_frame_files(scratch_->str(), t);
  }
  static void TearDownTestSuite() { delete scratch_; }
  static inline sot::testing::ScratchDir* scratch_ = nullptr;
};

// render-cues on the real frame: both images written, a bad camera is one error line with exit 2.
// SOTBENCH_KEEP_RENDER=1 keeps the scratch folder (the README's pictures come from it).
TEST_F(RealFrameCues, RenderCuesWritesTheImages) {
  const std::string img = scratch_->str() + "/cues_front.jpg", bev = scratch_->str() + "/cues_bev.png";
  const std::string cmd = std::string(SOTBENCH_BINARY) + " render-cues --dataroot " + scratch_->str() +
                          " --version v1.0-real-frame --scene scene-0061 --masks oracle";
  const auto r = sot::testing::run_command(cmd + " --image " + img + " --bev " + bev);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_GT(std::filesystem::file_size(img), 10000u);
  EXPECT_GT(std::filesystem::file_size(bev), 1000u);
  const auto bad = sot::testing::run_command(cmd + " --camera CAM_SIDE --image " + img);
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("CAM_SIDE"), std::string::npos) << bad.output;
  if (std::getenv("SOTBENCH_KEEP_RENDER") != nullptr) {
    scratch_->keep();
    std::cout << "kept " << scratch_->str() << "\n";
  }
}

}  // namespace

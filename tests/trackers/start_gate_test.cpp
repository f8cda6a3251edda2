// The start gate shared by p2p-style and the learned trackers (src/trackers/start_gate.hpp).
#include "src/trackers/start_gate.hpp"

#include <gtest/gtest.h>

namespace {

using sot::trackers::StartGate;

TEST(StartGate, RefusesALongFirstStepOnlyAfterSettling) {
  const Eigen::Vector3d at(10, 20, 1), x(1, 0, 0);
  StartGate gate(3, 1.0);
  gate.start(at);
  EXPECT_TRUE(gate.allows(at + 5 * x)) << "a box that has not held still yet may jump (its speed is unknown)";
  gate.record(at);
  gate.record(at + 0.02 * x);  // sub-cell jitter counts as holding still
  EXPECT_TRUE(gate.allows(at + 5 * x)) << "two still frames are not three";
  gate.record(at + 0.02 * x);
  EXPECT_EQ(gate.still_frames(), 3);
  EXPECT_FALSE(gate.allows(at + 1.6 * x));
  EXPECT_TRUE(gate.allows(at + 1.02 * x)) << "a start as long as start_max_m is allowed";
  EXPECT_TRUE(gate.allows(at + Eigen::Vector3d(0, 0, 3))) << "bird's-eye distance: z does not count";
  gate.record(at + 0.8 * x);  // it starts: the next steps are free again
  EXPECT_EQ(gate.still_frames(), 0);
  EXPECT_TRUE(gate.allows(at + 4 * x));
  gate.start(at);
  EXPECT_EQ(gate.still_frames(), 0) << "a new tracklet starts unsettled";
}

TEST(StartGate, FollowsTheGivenBoxesNotTheReferences) {
  // With the previous GT box as the reference a moving object's boxes move every frame, whatever
  // step the tracker took from each reference: the gate never settles.
  StartGate gate(3, 1.0);
  gate.start(Eigen::Vector3d::Zero());
  for (int k = 1; k <= 5; ++k) gate.record(Eigen::Vector3d(0.6 * k, 0, 0));
  EXPECT_EQ(gate.still_frames(), 0);
  EXPECT_TRUE(gate.allows(Eigen::Vector3d(5, 0, 0)));
}

TEST(StartGate, ZeroSettleFramesIsOff) {
  StartGate gate(0, 1.0);
  gate.start(Eigen::Vector3d::Zero());
  for (int k = 0; k < 10; ++k) gate.record(Eigen::Vector3d::Zero());
  EXPECT_TRUE(gate.allows(Eigen::Vector3d(100, 0, 0)));
  EXPECT_TRUE(StartGate{}.allows(Eigen::Vector3d(100, 0, 0))) << "a default gate is off";
}

}  // namespace

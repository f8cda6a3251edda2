// The start gate shared by p2p-style and the learned trackers (src/trackers/start_gate.hpp).
#include "src/trackers/start_gate.hpp"

#include <gtest/gtest.h>

namespace {

using sot::trackers::StartGate;

TEST(StartGate, RefusesALongFirstStepOnlyAfterSettling) {
  StartGate gate(3, 1.0);
  EXPECT_TRUE(gate.allows(5.0)) << "a box that has not held still yet may jump (its speed is unknown)";
  gate.record(0.0);
  gate.record(0.02);  // sub-cell jitter counts as holding still
  EXPECT_TRUE(gate.allows(5.0)) << "two still frames are not three";
  gate.record(0.0);
  EXPECT_EQ(gate.still_frames(), 3);
  EXPECT_FALSE(gate.allows(1.5));
  EXPECT_TRUE(gate.allows(1.0)) << "a start as long as start_max_m is allowed";
  gate.record(0.8);  // it starts: the next steps are free again
  EXPECT_EQ(gate.still_frames(), 0);
  EXPECT_TRUE(gate.allows(3.0));
  gate.reset();
  EXPECT_EQ(gate.still_frames(), 0);
}

TEST(StartGate, ZeroSettleFramesIsOff) {
  StartGate gate(0, 1.0);
  for (int k = 0; k < 10; ++k) gate.record(0.0);
  EXPECT_TRUE(gate.allows(100.0));
  EXPECT_TRUE(StartGate{}.allows(100.0)) << "a default gate is off";
}

}  // namespace

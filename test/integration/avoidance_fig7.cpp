// rostest, paper Fig. 7: "a target that is inside the body and requires walking". A left-wrist
// target inside the torso (config/demo_cases.yaml, fig7_inside_body): the avoidance holds the
// hand back, inside the yellow zone and more than the paper's 50 mm walking threshold from its
// target; the held hand stalls and the robot walks; it stops walking and reaches the target. No
// emergency stop, never near the red zone.
#include "avoidance_harness.h"

#include <cstdio>

namespace self_collision_avoidance
{
namespace test
{
namespace
{
constexpr double kPaperWalkingThreshold = 0.05;  // m, Section IV
constexpr double kReachTime = 120.0;             // s (real time), generous for a loaded machine
constexpr double kSettleWindow = 1.0;            // s over which the base must stand still

TEST(Fig7Test, TargetInsideTheBodyIsHeldBackThenWalkedToAndReached)
{
  bool up = false;
  AvoidanceHarness& harness = pipelineHarness(up);
  ASSERT_TRUE(up) << "no joint_states / avoidance_state: is the pipeline up?";
  const int left = harness.effector("left_arm");
  ASSERT_GE(left, 0);
  const int walk_x = harness.model().dofIndex("walk_x");
  const int walk_y = harness.model().dofIndex("walk_y");
  ASSERT_GE(walk_x, 0);
  ASSERT_GE(walk_y, 0);
  const Eigen::VectorXd q0 = harness.q();

  const Zones& zones = harness.config().zones;
  harness.resetTracking();
  const Eigen::Vector3d target = harness.publishTargetIn(left, "feet", demoCase("fig7_inside_body").target);
  // Held back: the avoidance active (inside the yellow zone, the interval open) while the hand is
  // further than the paper's threshold from its target, before the base has moved.
  double held_error = 0.0;
  const bool held = harness.waitFor(
      [&] {
        const Eigen::VectorXd q = harness.q();
        const double walked = std::hypot(q[walk_x] - q0[walk_x], q[walk_y] - q0[walk_y]);
        const TaskInterval i = harness.interval(left);
        const AvoidanceState state = harness.lastState();
        held_error = (harness.wrist(left) - target).norm();
        return walked < 0.005 && state.min_distance < zones.yellow_zone && (i.upper - i.lower).norm() > 1e-3 &&
               held_error > kPaperWalkingThreshold;
      },
      30.0);
  EXPECT_TRUE(held) << "the avoidance never held the hand back beyond the walking threshold";
  // Then walked to and reached, the base standing still.
  const bool reached = harness.waitFor(
      [&] {
        return (harness.wrist(left) - target).norm() < kReachTolerance && harness.jointSpeed(kSettleWindow) < 1e-3;
      },
      kReachTime);
  const Eigen::VectorXd q = harness.q();
  const double walked = std::hypot(q[walk_x] - q0[walk_x], q[walk_y] - q0[walk_y]);
  std::printf("[ Fig. 7 ] held %.4f m from the target; then walked %.3f m, wrist %.5f m from the target; minimum "
              "distance %.4f m\n",
              held_error, walked, (harness.wrist(left) - target).norm(), harness.trackedMinDistance());
  EXPECT_TRUE(reached) << "wrist " << (harness.wrist(left) - target).norm() << " m from the target";
  EXPECT_GT(walked, 0.02) << "it did not walk";
  EXPECT_FALSE(harness.trackedStop()) << harness.lastState().reason;
  EXPECT_GT(harness.trackedMinDistance(), 0.5 * zones.yellow_zone);
}

}  // namespace
}  // namespace test
}  // namespace self_collision_avoidance

int main(int argc, char** argv)
{
  return self_collision_avoidance::test::runPipelineTests(argc, argv, "avoidance_fig7_test");
}

// rostest, paper Fig. 5(b), a standing robot (walking off in the launch): a left-wrist target
// inside the yellow zone next to the thigh (here: inside the thigh/pelvis, which no posture of
// the standing robot reaches). The hand settles at the edge of its task
// interval (velocity < 1e-4 m/s), the distance between the red and the yellow zone, no stop;
// once the target is moved out of the yellow zone the interval decays and the target is reached.
#include "avoidance_harness.h"

#include <cstdio>

namespace self_collision_avoidance
{
namespace test
{
namespace
{
const Eigen::Vector3d kInside(0.0, 0.12, 0.55);   // root frame, m: inside the upper thigh
const Eigen::Vector3d kOutside(0.22, 0.25, 0.65);  // in front of the hip, outside the yellow zone
constexpr double kSettleWindow = 1.0;              // s over which the wrist speed is measured
constexpr double kSettleTime = 150.0;              // s (real time), generous
constexpr double kReachTime = 30.0;                // s

TEST(Fig5bTest, TargetInsideTheYellowZoneSettlesAtTheIntervalEdge)
{
  bool up = false;
  AvoidanceHarness& harness = pipelineHarness(up);
  ASSERT_TRUE(up) << "no joint_states / avoidance_state: is the pipeline up?";
  const int left = harness.effector("left_arm");
  ASSERT_GE(left, 0);
  const Zones& zones = harness.config().zones;

  harness.resetTracking();
  harness.publishTarget(left, kInside);
  ros::WallDuration(2.0).sleep();  // under way
  const bool settled =
      harness.waitFor([&] { return harness.wristSpeed(left, kSettleWindow) < kSettleSpeed; }, kSettleTime);
  const double speed = harness.wristSpeed(left, kSettleWindow);
  EXPECT_TRUE(settled) << "wrist still moving at " << speed << " m/s";
  const AvoidanceState state = harness.lastState();
  Eigen::Vector3d commanded;
  const TaskInterval interval = harness.interval(left, &commanded);
  const Eigen::Vector3d wrist = harness.wrist(left);
  std::printf("[ Fig. 5(b) ] settled: distance %.4f m (%s - %s), minimum on the way %.4f m, wrist %.4f m from "
              "the target, %.4f m from the commanded target, speed %.2e m/s\n",
              state.min_distance, state.link_a.c_str(), state.link_b.c_str(), harness.trackedMinDistance(),
              (wrist - kInside).norm(), (wrist - commanded).norm(), speed);
  EXPECT_FALSE(harness.trackedStop()) << state.reason;
  EXPECT_GT(harness.trackedMinDistance(), zones.red_zone);
  EXPECT_GT(state.min_distance, zones.red_zone);
  EXPECT_LT(state.min_distance, zones.yellow_zone);  // held inside the yellow zone, pushing
  // The interval is open and the wrist sits at its edge: at the commanded target, x_task + x_disp.
  EXPECT_GT((interval.upper - interval.lower).norm(), 1e-3);
  EXPECT_GT((wrist - kInside).norm(), 5e-3);
  EXPECT_LT((wrist - commanded).norm(), kReachTolerance);

  // Out of the yellow zone: the interval decays to zero and the target is reached exactly.
  harness.publishTarget(left, kOutside);
  const bool reached = harness.waitFor(
      [&] {
        const TaskInterval i = harness.interval(left);
        return (i.upper - i.lower).norm() < 1e-4 && (harness.wrist(left) - kOutside).norm() < kReachTolerance;
      },
      kReachTime);
  EXPECT_TRUE(reached) << "wrist " << (harness.wrist(left) - kOutside).norm() << " m from the target, interval "
                       << (harness.interval(left).upper - harness.interval(left).lower).norm();
  EXPECT_FALSE(harness.emergencyStop());
}

}  // namespace
}  // namespace test
}  // namespace self_collision_avoidance

int main(int argc, char** argv)
{
  return self_collision_avoidance::test::runPipelineTests(argc, argv, "avoidance_fig5b_test");
}

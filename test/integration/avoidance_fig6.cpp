// rostest, paper Fig. 6: the left wrist from a start to a target, both outside the yellow zone,
// on a straight path that passes the thigh through the yellow zone. With avoidance the minimum
// distance stays above the red zone, the target is then reached within 1 mm and nothing stops;
// the same run with the avoidance disabled (dynamic_reconfigure enabled:=false) comes closer,
// and where it reaches the red zone the stop latches: disabling the avoidance never disables
// the stop. Last, disabled, a target inside the thigh drives the hand into it: the stop latches.
// Run twice: in one manager (avoidance_fig6.test) and every nodelet in its own process
// (avoidance_fig6_standalone.test, bringup.launch standalone:=true), told apart by ~standalone.
#include "avoidance_harness.h"

#include <cstdio>

namespace self_collision_avoidance
{
namespace test
{
namespace
{
// In the frame of the feet (x forward, y left, z up; m), so that both runs see the same geometry
// even if the robot walked in between (the avoidance holds the hand back inside the yellow zone,
// which can trigger walking, paper Section IV). In front of the left thigh and behind it, both
// outside the yellow zone: the straight path between them runs 5 mm outside the thigh's
// surface, so the forearm's end (which covers the wrist) must cut into it.
const Eigen::Vector3d kStart(0.22, 0.15, 0.55);
const Eigen::Vector3d kTarget(-0.20, 0.15, 0.55);
constexpr double kReachTime = 30.0;  // s, generous (real time on a shared machine)
const std::string kFeet = "feet";
// Inside the left thigh (Fig. 6's start is in front of it): with the avoidance off the hand
// goes straight in.
const Eigen::Vector3d kInsideThigh(0.0, 0.10, 0.55);

struct Result
{
  bool reached = false;
  double min_distance = 0.0;
  bool stopped = false;
  double final_distance = 0.0;
  double walked = 0.0;  // m, base displacement during the crossing
};

// Every crossing starts alike: back to the rest posture (no target), then to the start, each
// time until the joints have settled, so both runs begin from the same posture.
Result crossing(AvoidanceHarness& harness, int left)
{
  Result r;
  auto settled = [&] { return harness.jointSpeed(0.5) < 1e-3; };
  harness.clearTarget(left);
  ros::WallDuration(0.5).sleep();
  EXPECT_TRUE(harness.waitFor(settled, kReachTime)) << "not settled at rest";
  const Eigen::Vector3d start = harness.publishTargetIn(left, kFeet, kStart);
  EXPECT_TRUE(harness.waitFor([&] { return (harness.wrist(left) - start).norm() < kReachTolerance; }, kReachTime))
      << "start not reached: wrist at " << harness.wrist(left).transpose();
  EXPECT_TRUE(harness.waitFor(settled, kReachTime)) << "not settled at the start";
  // The start itself is outside the yellow zone (Fig. 6: "the start posture and the target
  // posture do not violate the yellow zone").
  EXPECT_GE(harness.lastState().min_distance, harness.config().zones.yellow_zone);
  auto base = [&] {
    const Eigen::VectorXd q = harness.q();
    const KinematicModel& m = harness.model();
    return Eigen::Vector2d(q[m.dofIndex("walk_x")], q[m.dofIndex("walk_y")]);
  };
  const Eigen::Vector2d base_at_start = base();
  harness.resetTracking();
  const Eigen::Vector3d target = harness.publishTargetIn(left, kFeet, kTarget);
  r.reached = harness.waitFor([&] { return (harness.wrist(left) - target).norm() < kReachTolerance; }, kReachTime);
  ros::WallDuration(0.2).sleep();
  r.min_distance = harness.trackedMinDistance();
  r.stopped = harness.trackedStop() || harness.emergencyStop();
  r.final_distance = harness.lastState().min_distance;
  r.walked = (base() - base_at_start).norm();
  return r;
}

// Where the pipeline runs, as the .test file says (~standalone): in the one manager (~manager)
// every pipeline topic is published by the manager's process; standalone (bringup.launch
// standalone:=true, avoidance_fig6_standalone.test) each by the process of its own nodelet, so
// the crossing below goes over TCPROS between processes.
TEST(Fig6Test, PipelineProcesses)
{
  ros::NodeHandle pnh("~");
  bool standalone = false;
  std::string manager;
  pnh.param("standalone", standalone, false);
  pnh.param<std::string>("manager", manager, "/sca_manager");
  AvoidanceHarness& harness = *new AvoidanceHarness();  // never destroyed: spinner threads
  ASSERT_TRUE(harness.waitFor([&] { return harness.haveJointState() && harness.haveState(); }, 60.0))
      << "no joint_states / avoidance_state: is the pipeline up?";
  const std::vector<std::pair<std::string, std::string>> topic_nodelet = {
      {names::kSelfDistance, "self_distance"},
      {names::kAvoidanceState, "collision_avoidance"},
      {names::kJointCommand, "motion_control"},
      {names::kJointStates, "kinematic_sim"}};
  const auto publishers = topicPublishers();
  for (const auto& tn : topic_nodelet)
  {
    const auto it = publishers.find(ros::names::resolve(tn.first));
    ASSERT_NE(it, publishers.end()) << tn.first << " has no publisher";
    const std::string expected = ros::names::resolve(standalone ? tn.second : manager);
    EXPECT_EQ(it->second, std::set<std::string>{expected}) << tn.first;
  }
  EXPECT_EQ(ros::service::exists(manager + "/list", false), !standalone) << manager;
}

TEST(Fig6Test, CrossingTheYellowZoneWithAndWithoutAvoidance)
{
  bool up = false;
  AvoidanceHarness& harness = pipelineHarness(up);
  ASSERT_TRUE(up) << "no joint_states / avoidance_state: is the pipeline up?";
  const int left = harness.effector("left_arm");
  ASSERT_GE(left, 0);
  const Zones& zones = harness.config().zones;

  ASSERT_TRUE(harness.setEnabled(true));
  const Result on = crossing(harness, left);
  EXPECT_TRUE(on.reached) << "target not reached with avoidance: wrist " << harness.wrist(left).transpose();
  EXPECT_FALSE(on.stopped) << harness.lastState().reason;
  EXPECT_GT(on.min_distance, zones.red_zone);
  // The path does enter the yellow zone (else the test would prove nothing).
  EXPECT_LT(on.min_distance, zones.yellow_zone);
  EXPECT_GE(on.final_distance, zones.yellow_zone);  // the target posture is outside it

  ASSERT_TRUE(harness.setEnabled(false));
  ASSERT_TRUE(harness.waitFor([&] { return harness.lastState().mode == AvoidanceState::DISABLED; }, 5.0));
  const Result off = crossing(harness, left);
  // Disabled, the red-zone stop is still in force: it latched exactly if the red zone was entered.
  EXPECT_EQ(off.stopped, off.min_distance < zones.red_zone) << "min distance " << off.min_distance;
  // On again before the forced reset: the recovery's virtual force pushes the hand out.
  ASSERT_TRUE(harness.setEnabled(true));
  if (off.stopped)
  {
    ResetEmergencyStop::Response response;
    ASSERT_TRUE(harness.reset(true, "rostest: the disabled crossing reached the red zone", response));
    EXPECT_TRUE(response.success) << response.message;
    EXPECT_TRUE(harness.waitFor([&] { return harness.lastState().mode == AvoidanceState::NORMAL; }, kReachTime))
        << "no recovery: " << harness.lastState().reason;
  }
  EXPECT_LT(off.min_distance, on.min_distance);

  std::printf("[ Fig. 6 ] minimum distance over the crossing: with avoidance %.4f m, without %.4f m "
              "(yellow zone %.3f m, red zone %.3f m); the base walked %.3f m / %.3f m\n",
              on.min_distance, off.min_distance, zones.yellow_zone, zones.red_zone, on.walked, off.walked);
  RecordProperty("min_distance_with_avoidance_m", std::to_string(on.min_distance));
  RecordProperty("min_distance_without_avoidance_m", std::to_string(off.min_distance));
}

// The avoidance switched off through dynamic_reconfigure (as for a comparison run) leaves the
// red-zone stop in force: a target inside the thigh drives the hand into it, and the stop latches
// at the red zone and holds every DOF.
TEST(Fig6Test, DisabledAvoidanceStillStopsInTheRedZone)
{
  AvoidanceHarness& harness = *new AvoidanceHarness();  // never destroyed: spinner threads
  ASSERT_TRUE(harness.waitFor([&] { return harness.haveJointState() && harness.haveState(); }, 60.0))
      << "no joint_states / avoidance_state: is the pipeline up?";
  const int left = harness.effector("left_arm");
  ASSERT_GE(left, 0);
  const Zones& zones = harness.config().zones;
  ASSERT_TRUE(harness.waitFor(
      [&] { return !harness.emergencyStop() && harness.lastState().mode == AvoidanceState::NORMAL; }, kReachTime))
      << "stopped before the test: " << harness.lastState().reason;
  ASSERT_TRUE(harness.setEnabled(false));
  ASSERT_TRUE(harness.waitFor([&] { return harness.lastState().mode == AvoidanceState::DISABLED; }, 5.0));
  harness.resetTracking();
  harness.publishTargetIn(left, kFeet, kInsideThigh);
  const bool stopped = harness.waitFor([&] { return harness.emergencyStop(); }, kReachTime);
  ASSERT_TRUE(stopped) << "no stop with the avoidance disabled: min distance " << harness.trackedMinDistance();
  // The avoidance_state of the stopping cycle comes on a connection of its own: it may arrive
  // after the latched emergency_stop.
  harness.waitFor([&] { return harness.lastState().mode == AvoidanceState::STOPPED; }, 2.0);
  const double min_distance = harness.trackedMinDistance();
  EXPECT_LT(min_distance, zones.red_zone);
  EXPECT_GT(min_distance, zones.red_zone - 0.01) << "the stop latched late";
  EXPECT_EQ(harness.lastState().mode, AvoidanceState::STOPPED);
  // Held: nothing moves while the stop is latched.
  ros::WallDuration(0.5).sleep();
  EXPECT_LT(harness.jointSpeed(0.3), 1e-9);
  std::printf("[ Fig. 6 ] avoidance disabled: the stop latched at %.4f m (red zone %.3f m): %s\n", min_distance,
              zones.red_zone, harness.lastState().reason.c_str());
  harness.clearTarget(left);
  ResetEmergencyStop::Response response;
  ASSERT_TRUE(harness.setEnabled(true));
  ASSERT_TRUE(harness.reset(true, "rostest: recover after the disabled stop", response));
  EXPECT_TRUE(response.success) << response.message;
}

}  // namespace
}  // namespace test
}  // namespace self_collision_avoidance

int main(int argc, char** argv)
{
  return self_collision_avoidance::test::runPipelineTests(argc, argv, "avoidance_fig6_test");
}

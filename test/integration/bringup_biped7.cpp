// rostest of the second robot through the whole pipeline: bringup.launch robot:=biped7
// loads the FITTED config/biped7.yaml (fit_capsules' output) and runs:
// - self_distance publishes, computed on biped7's segments, at the rest posture outside the
//   yellow zone (the fitter chose it so);
// - walking off (the .test file), a left-hand target just in front of the chest, where the hand's
//   capsule would cut into the torso's: the hand enters the yellow zone and the avoidance keeps it
//   outside the red zone, no emergency stop;
// - a free target near the hand is reached within 1 mm.
#include "avoidance_harness.h"

#include <self_collision_avoidance/SelfDistance.h>

#include <algorithm>
#include <set>

namespace self_collision_avoidance
{
namespace test
{
namespace
{
constexpr double kTimeout = 60.0;  // s, generous: real time on a shared machine

class SelfDistanceWatch
{
public:
  explicit SelfDistanceWatch(ros::NodeHandle& nh)
  {
    sub_ = nh.subscribe(names::kSelfDistance, 10, &SelfDistanceWatch::callback, this);
  }
  bool have()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return have_;
  }
  SelfDistance last()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_;
  }

private:
  void callback(const SelfDistance::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_ = *msg;
    have_ = true;
  }
  ros::Subscriber sub_;
  std::mutex mutex_;
  SelfDistance last_;
  bool have_ = false;
};

AvoidanceHarness& harness()
{
  // Never destroyed: the spinner threads may still call back into it at exit.
  static AvoidanceHarness& h = *new AvoidanceHarness();
  return h;
}
}  // namespace

TEST(BringupBiped7, SelfDistancePublishesOnTheFittedModel)
{
  AvoidanceHarness& h = harness();
  SelfDistanceWatch& watch = *new SelfDistanceWatch(h.nh());
  ASSERT_TRUE(h.waitFor([&] { return watch.have() && h.haveJointState(); }, kTimeout))
      << "no self_distance / joint_states: did bringup.launch robot:=biped7 start?";
  // The loaded robot is biped7 with its fitted segments.
  const RobotConfig& config = h.config();
  EXPECT_GE(h.model().dofIndex("LeftElbow"), 0);
  EXPECT_EQ(config.capsules.segments.size(), 15u);
  std::set<std::string> segment_links;
  for (const Segment& s : config.capsules.segments)
    segment_links.insert(s.link);
  EXPECT_TRUE(segment_links.count("Torso") && segment_links.count("LeftForearm") && segment_links.count("RightHand"));
  // Settled at the rest posture: the message names two of those segments, outside the yellow zone.
  ASSERT_TRUE(h.waitFor([&] { return h.jointSpeed(0.5) < 1e-3; }, kTimeout)) << "not settled at rest";
  ros::WallDuration(0.2).sleep();
  const SelfDistance d = watch.last();
  EXPECT_TRUE(segment_links.count(d.min_link_a)) << d.min_link_a;
  EXPECT_TRUE(segment_links.count(d.min_link_b)) << d.min_link_b;
  EXPECT_GE(d.min_distance, config.zones.yellow_zone) << d.min_link_a << " - " << d.min_link_b;
  EXPECT_GT(d.coarse_evaluations, 0u);
  EXPECT_EQ(d.joint_state.name.size(), static_cast<std::size_t>(h.model().dofCount()));
}

TEST(BringupBiped7, TargetAtTheChestIsHeldOutsideTheRedZone)
{
  AvoidanceHarness& h = harness();
  ASSERT_TRUE(h.waitFor([&] { return h.haveJointState() && h.haveState(); }, kTimeout));
  const int left = h.effector("left_arm");
  ASSERT_GE(left, 0);
  ASSERT_TRUE(h.waitFor([&] { return h.jointSpeed(0.5) < 1e-3; }, kTimeout)) << "not settled at rest";
  h.resetTracking();
  // In front of the chest, about 1.5 cm outside the torso's fitted fine capsules (Torso frame)
  // as it is now: the hand's own capsule (radius 0.043 m around the palm) would cut into the torso
  // unless the arm stops short or the waist moves the torso away.
  const Eigen::Vector3d target = h.publishTargetIn(left, "Torso", Eigen::Vector3d(0.125, 0.0, 0.25));
  ros::WallDuration(1.0).sleep();
  // Watched until the joints settle or kTimeout s pass. Settling is not asserted here: how the
  // joint center converges is the avoidance's own suite (avoidance_fig6, avoidance_fig5b); this
  // one asks that the fitted model keeps biped7 out of the red zone over the whole approach.
  const bool settled = h.waitFor([&] { return h.jointSpeed(0.5) < 1e-3; }, kTimeout);
  const double min_distance = h.trackedMinDistance();
  EXPECT_GT(h.statesSeen(), 0);
  EXPECT_GT(min_distance, h.config().zones.red_zone);
  EXPECT_FALSE(h.trackedStop() || h.emergencyStop()) << h.lastState().reason;
  // The scenario did reach the avoidance: the hand came into the yellow zone (where the hand
  // ends up depends on how far the nullspace moves the waist out of the way: not asserted).
  EXPECT_LT(min_distance, h.config().zones.yellow_zone);
  EXPECT_GT(h.lastState().min_distance, h.config().zones.red_zone);
  std::printf("[ INFO     ] target at the chest: minimum distance %.1f mm, at the end %s - %s, hand %.1f mm from the "
              "target, %s\n",
              min_distance * 1e3, h.lastState().link_a.c_str(), h.lastState().link_b.c_str(),
              (h.wrist(left) - target).norm() * 1e3, settled ? "settled" : "still moving");
  h.clearTarget(left);
}

TEST(BringupBiped7, FreeTargetIsReached)
{
  AvoidanceHarness& h = harness();
  ASSERT_TRUE(h.waitFor([&] { return h.haveJointState() && h.haveState(); }, kTimeout));
  const int left = h.effector("left_arm");
  ASSERT_GE(left, 0);
  h.clearTarget(left);
  ros::WallDuration(0.5).sleep();
  ASSERT_TRUE(h.waitFor([&] { return h.jointSpeed(0.5) < 1e-3; }, kTimeout)) << "not settled at rest";
  h.resetTracking();
  // 8 cm forward and 5 cm up from the hand at rest (away from the body).
  const Eigen::Vector3d target = h.wrist(left) + Eigen::Vector3d(0.08, 0.0, 0.05);
  h.publishTarget(left, target);
  EXPECT_TRUE(h.waitFor([&] { return (h.wrist(left) - target).norm() < kReachTolerance; }, kTimeout))
      << "not reached: hand " << h.wrist(left).transpose() << ", target " << target.transpose();
  EXPECT_FALSE(h.trackedStop() || h.emergencyStop()) << h.lastState().reason;
  EXPECT_GT(h.trackedMinDistance(), h.config().zones.red_zone);
}

}  // namespace test
}  // namespace self_collision_avoidance

int main(int argc, char** argv)
{
  return self_collision_avoidance::test::runPipelineTests(argc, argv, "bringup_biped7_test");
}

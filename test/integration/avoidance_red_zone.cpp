// rostest, red zone: no simulator runs; this node publishes joint_states itself. A
// jump into a red-zone posture latches the emergency stop in the very cycle computed at it, the
// joint commands hold; a plain reset is refused while inside the red zone; a forced reset
// enters recovery and, with this node now integrating joint_command like the simulator, the
// virtual force alone pushes the robot out of the yellow zone.
#include "avoidance_harness.h"

#include <self_collision_avoidance/SelfDistance.h>
#include <self_collision_avoidance/self_distance.h>

#include <algorithm>
#include <cstdio>
#include <random>

namespace self_collision_avoidance
{
namespace test
{
namespace
{
constexpr double kPublishRate = 500.0;  // Hz, joint_states from this node
constexpr double kRecoveryTime = 60.0;  // s (real time), generous

// The robot as this node simulates it: publishes q at kPublishRate; in `follow` mode q takes the
// positions of every joint_command first (the kinematic simulator's exact integration).
class TestSimulator
{
public:
  TestSimulator(ros::NodeHandle& nh, const KinematicModel& model, const Eigen::VectorXd& q)
    : model_(model), map_(model), q_(q)
  {
    pub_ = nh.advertise<sensor_msgs::JointState>(names::kJointStates, 10);
    command_sub_ = nh.subscribe(names::kJointCommand, 100, &TestSimulator::commandCallback, this,
                                ros::TransportHints().tcpNoDelay());
    timer_ = nh.createWallTimer(ros::WallDuration(1.0 / kPublishRate),
                                [this](const ros::WallTimerEvent&) { publish(); });
  }

  // Publishes q from the next cycle on; markedStamp() is then the stamp of its first message.
  void set(const Eigen::VectorXd& q)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    q_ = q;
    mark_next_ = true;
    marked_ = ros::Time();
  }
  ros::Time markedStamp()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return marked_;
  }
  void follow(bool on)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    follow_ = on;
  }
  // joint_command seen since clearCommands(): did every one hold (zero velocity, one position)?
  void clearCommands()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    commands_ = 0;
    held_ = true;
    first_command_.resize(0);
  }
  int commands()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return commands_;
  }
  bool held()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return held_;
  }

private:
  void publish()
  {
    sensor_msgs::JointStatePtr msg(new sensor_msgs::JointState);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      toJointStateMsg(model_, q_, *msg);
      msg->header.stamp = ros::Time::now();
      if (mark_next_)
      {
        marked_ = msg->header.stamp;
        mark_next_ = false;
      }
    }
    pub_.publish(sensor_msgs::JointStateConstPtr(msg));
  }
  void commandCallback(const sensor_msgs::JointState::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Eigen::VectorXd q = q_;
    std::string error;
    if (!map_.read(msg->name, msg->position, q, error))
      return;
    ++commands_;
    if (first_command_.size() == 0)
      first_command_ = q;
    for (double v : msg->velocity)
      held_ = held_ && v == 0.0;
    held_ = held_ && (q - first_command_).cwiseAbs().maxCoeff() == 0.0;
    if (follow_)
      q_ = q;
  }

  const KinematicModel& model_;
  JointNameMap map_;
  ros::Publisher pub_;
  ros::Subscriber command_sub_;
  ros::WallTimer timer_;
  std::mutex mutex_;
  Eigen::VectorXd q_;
  bool follow_ = false;
  bool mark_next_ = false;
  ros::Time marked_;
  int commands_ = 0;
  bool held_ = true;
  Eigen::VectorXd first_command_;
};

// A posture just inside the red zone: along the line from the rest posture to a random arm
// posture (fixed seed) that collides, the point where the distance is half the red zone.
Eigen::VectorXd redZonePosture(const KinematicModel& model, const RobotConfig& config, double* distance)
{
  SelfDistanceCalculator calculator(model, config.capsules, config.zones);
  SelfDistanceResult result = calculator.makeResult();
  KinematicState state = model.makeState();
  auto d = [&](const Eigen::VectorXd& q) {
    model.forwardKinematics(q, state);
    calculator.compute(state, result);
    return result.minimum.distance;
  };
  const double wanted = 0.5 * config.zones.red_zone;
  std::mt19937 rng(2006);
  for (int attempt = 0; attempt < 10000; ++attempt)
  {
    Eigen::VectorXd far = config.rest_posture;
    for (int i = 0; i < model.dofCount(); ++i)
    {
      const std::string& name = model.dofs()[i].name;
      if (name.rfind("l_", 0) == 0)  // the left arm only
        far[i] = std::uniform_real_distribution<double>(model.dofs()[i].lower, model.dofs()[i].upper)(rng);
    }
    if (d(far) > -0.01)
      continue;
    double lo = 0.0, hi = 1.0;  // d(rest) > wanted > d(far)
    for (int k = 0; k < 50; ++k)
    {
      const double mid = 0.5 * (lo + hi);
      (d(config.rest_posture + mid * (far - config.rest_posture)) > wanted ? lo : hi) = mid;
    }
    const Eigen::VectorXd q = config.rest_posture + hi * (far - config.rest_posture);
    *distance = d(q);
    if (*distance < config.zones.red_zone && *distance > 0.0)
      return q;
  }
  return Eigen::VectorXd();
}

TEST(RedZoneTest, StopLatchesResetRefusedForcedResetRecovers)
{
  // Never destroyed (nor the simulator below): the spinner threads may still call back into
  // them at exit.
  AvoidanceHarness& harness = *new AvoidanceHarness(false);
  const KinematicModel& model = harness.model();
  const RobotConfig& config = harness.config();
  double red_distance = 0.0;
  const Eigen::VectorXd q_red = redZonePosture(model, config, &red_distance);
  ASSERT_EQ(q_red.size(), model.dofCount()) << "no red-zone posture found";
  std::printf("[ red zone ] posture at %.4f m (red zone %.3f m)\n", red_distance, config.zones.red_zone);

  TestSimulator& sim = *new TestSimulator(harness.nh(), model, config.rest_posture);
  ASSERT_TRUE(harness.waitFor([&] { return harness.haveState(); }, 60.0)) << "no avoidance_state";
  ASSERT_TRUE(harness.waitFor([&] { return harness.statesSeen() > 100; }, 30.0));
  EXPECT_FALSE(harness.emergencyStop());
  EXPECT_EQ(harness.lastState().mode, AvoidanceState::NORMAL);

  // The zones are start-up values (the self distance judges by the same ones): no
  // dynamic_reconfigure parameter changes the red zone.
  EXPECT_TRUE(std::isnan(harness.setDouble("red_zone", 0.004)));

  // Into the red zone: the first cycle computed at a red joint state stops, and so does every
  // later one. (The first red joint state itself may be skipped: the pipeline computes at the
  // freshest joint state; every joint state from markedStamp() on is red.)
  sim.set(q_red);
  std::vector<AvoidanceState> at_red;
  ASSERT_TRUE(harness.waitFor(
      [&] {
        if (sim.markedStamp().isZero())
          return false;
        at_red = harness.statesFrom(sim.markedStamp());
        return !at_red.empty();
      },
      10.0))
      << "no avoidance_state for a red joint state";
  const AvoidanceState first_red = at_red.front();
  std::printf("[ red zone ] first avoidance_state at a red joint state: %.6f s after the first red one\n",
              (first_red.header.stamp - sim.markedStamp()).toSec());
  EXPECT_TRUE(first_red.emergency_stop) << "not stopped in the first cycle at a red joint state";
  EXPECT_EQ(first_red.mode, AvoidanceState::STOPPED);
  EXPECT_EQ(first_red.zone, SelfDistance::RED);
  EXPECT_NE(first_red.reason.find("red zone"), std::string::npos) << first_red.reason;
  EXPECT_TRUE(harness.waitFor([&] { return harness.emergencyStop(); }, 2.0)) << "emergency_stop not latched";
  const std::vector<AvoidanceState> red_states = harness.statesFrom(sim.markedStamp());
  const auto not_stopped = std::count_if(red_states.begin(), red_states.end(), [](const AvoidanceState& s) {
    return !s.emergency_stop || s.mode != AvoidanceState::STOPPED;
  });
  EXPECT_EQ(not_stopped, 0) << "of " << red_states.size() << " cycles at red joint states";

  // The joint commands hold: zero velocity, one position.
  ros::WallDuration(0.3).sleep();
  sim.clearCommands();
  ros::WallDuration(1.0).sleep();
  EXPECT_GT(sim.commands(), 10);
  EXPECT_TRUE(sim.held()) << "joint_command moved during the stop";

  // A plain reset is refused inside the red zone; the stop stays.
  ResetEmergencyStop::Response response;
  ASSERT_TRUE(harness.reset(false, "rostest: plain", response));
  EXPECT_FALSE(response.success) << response.message;
  ros::WallDuration(0.2).sleep();
  EXPECT_TRUE(harness.emergencyStop());
  EXPECT_EQ(harness.lastState().mode, AvoidanceState::STOPPED);

  // A forced reset recovers: this node now executes joint_command; the virtual force pushes out.
  sim.follow(true);
  ASSERT_TRUE(harness.reset(true, "rostest: forced", response));
  EXPECT_TRUE(response.success) << response.message;
  EXPECT_TRUE(harness.waitFor([&] { return harness.lastState().mode == AvoidanceState::RECOVERY; }, 5.0));
  harness.resetTracking();  // from here on no stop may come
  const bool recovered = harness.waitFor(
      [&] {
        const AvoidanceState s = harness.lastState();
        return s.mode == AvoidanceState::NORMAL && s.min_distance >= config.zones.yellow_zone;
      },
      kRecoveryTime);
  const AvoidanceState last = harness.lastState();
  std::printf("[ red zone ] after the forced reset: mode %u, distance %.4f m, minimum %.4f m\n", last.mode,
              last.min_distance, harness.trackedMinDistance());
  EXPECT_TRUE(recovered) << "still at " << last.min_distance << " m, mode " << int(last.mode);
  EXPECT_FALSE(harness.trackedStop()) << "stopped again during the recovery: " << last.reason;
  EXPECT_FALSE(harness.emergencyStop());
}

}  // namespace
}  // namespace test
}  // namespace self_collision_avoidance

int main(int argc, char** argv)
{
  return self_collision_avoidance::test::runPipelineTests(argc, argv, "avoidance_red_zone_test", 3);
}

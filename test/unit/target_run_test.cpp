// The classification of one experiment target (reached, walked, interval, out of reach,
// failed) on synthetic motions whose class is known by construction.
#include <self_collision_avoidance/target_run.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

using namespace self_collision_avoidance;

namespace
{
TargetRunConfig config()
{
  TargetRunConfig c;
  c.reach_tolerance = 1e-3;
  c.settle_speed = 1e-4;
  c.settle_window = 0.2;
  c.walk_distance = 0.01;
  c.time_limit = 10.0;
  return c;
}

const Eigen::Vector3d kTarget(0.3, 0.2, 0.8);
const Eigen::Vector3d kStart(0.2, 0.25, 0.7);
constexpr double kDt = 0.001;

// Feeds samples at 1 kHz until the run finishes or `duration` passes; `make` fills one sample.
TargetRun run(const std::function<void(double, TargetRunSample&)>& make, double duration = 20.0,
              const TargetRunConfig& c = config())
{
  TargetRun r(c, kTarget);
  for (double t = 0.0; t < duration && !r.finished(); t += kDt)
  {
    TargetRunSample s;
    s.time = t;
    s.effector = kStart;
    s.base.setZero();
    s.min_distance = 0.08;
    s.zone = Zone::Warning;
    s.emergency_stop = false;
    s.avoidance_active = false;
    s.interval_active = false;
    make(t, s);
    r.add(s);
  }
  return r;
}

// First-order convergence from kStart to `end` with time constant tau.
Eigen::Vector3d approach(const Eigen::Vector3d& end, double t, double tau = 0.2)
{
  return end + (kStart - end) * std::exp(-t / tau);
}
}  // namespace

TEST(TargetRun, ConvergingToTheTargetIsReached)
{
  const TargetRun r = run([](double t, TargetRunSample& s) { s.effector = approach(kTarget, t); });
  ASSERT_TRUE(r.finished());
  EXPECT_EQ(r.outcome(), TargetOutcome::Reached);
  EXPECT_LT(r.error(), 1e-3);
  EXPECT_GT(r.settleTime(), 1.0);  // exp(-t/0.2) * 0.17 m < 2e-5 m only after ~1.8 s
  EXPECT_FALSE(r.redZoneEntered());
  EXPECT_DOUBLE_EQ(r.minDistance(), 0.08);
}

TEST(TargetRun, ReachingAfterTheBaseMovedIsWalked)
{
  const TargetRun r = run([](double t, TargetRunSample& s) {
    s.effector = approach(kTarget, t);
    s.base = Eigen::Vector3d(0.3 * (1.0 - std::exp(-t / 0.2)), 0.0, 0.0);
  });
  ASSERT_TRUE(r.finished());
  EXPECT_EQ(r.outcome(), TargetOutcome::Walked);
  EXPECT_NEAR(r.walkedDistance(), 0.3, 1e-3);
}

TEST(TargetRun, SettlingAwayWithAvoidanceAndIntervalIsInterval)
{
  const Eigen::Vector3d edge = kTarget + Eigen::Vector3d(0.0, 0.04, 0.0);
  const TargetRun r = run([&edge](double t, TargetRunSample& s) {
    s.effector = approach(edge, t);
    s.avoidance_active = true;
    s.interval_active = true;
    s.zone = Zone::Yellow;
    s.min_distance = 0.03;
  });
  ASSERT_TRUE(r.finished());
  EXPECT_EQ(r.outcome(), TargetOutcome::Interval);
  EXPECT_NEAR(r.error(), 0.04, 1e-4);
}

TEST(TargetRun, SettlingAwayWithoutAvoidanceAtAJointLimitIsOutOfReach)
{
  const Eigen::Vector3d nearest = kTarget + Eigen::Vector3d(0.0, 0.0, 0.3);
  const TargetRun r = run([&nearest](double t, TargetRunSample& s) {
    s.effector = approach(nearest, t);
    s.at_joint_limit = true;
  });
  ASSERT_TRUE(r.finished());
  EXPECT_EQ(r.outcome(), TargetOutcome::OutOfReach);
}

TEST(TargetRun, SettlingAwayWithoutAvoidanceNorJointLimitFailsWhenTheRobotCanWalk)
{
  const Eigen::Vector3d nearest = kTarget + Eigen::Vector3d(0.0, 0.0, 0.3);
  const TargetRun r = run([&nearest](double t, TargetRunSample& s) { s.effector = approach(nearest, t); });
  ASSERT_TRUE(r.finished());
  EXPECT_EQ(r.outcome(), TargetOutcome::Failed);
}

TEST(TargetRun, SettlingAwayWithoutWalkingDofsIsOutOfReach)
{
  const Eigen::Vector3d nearest = kTarget + Eigen::Vector3d(0.0, 0.0, 0.3);
  TargetRunConfig c = config();
  c.can_walk = false;
  const TargetRun r = run([&nearest](double t, TargetRunSample& s) { s.effector = approach(nearest, t); }, 20.0, c);
  ASSERT_TRUE(r.finished());
  EXPECT_EQ(r.outcome(), TargetOutcome::OutOfReach);
}

TEST(TargetRun, DofsAtLimit)
{
  const KinematicModel model = KinematicModel::fromUrdfFile(std::string(SCA_SOURCE_DIR) + "/urdf/humanoid.urdf");
  Eigen::VectorXd q = 0.5 * (model.lowerLimits() + model.upperLimits());
  std::vector<int> all(static_cast<std::size_t>(model.dofCount()));
  for (int d = 0; d < model.dofCount(); ++d)
    all[static_cast<std::size_t>(d)] = d;
  EXPECT_TRUE(dofsAtLimit(model, q, all, 1e-3).empty());
  const int last = model.dofCount() - 1;
  q[last] = model.upperLimits()[last] - 5e-4;
  q[0] = model.lowerLimits()[0] + 2e-3;
  EXPECT_EQ(dofsAtLimit(model, q, all, 1e-3), std::vector<int>{ last });
  EXPECT_TRUE(dofsAtLimit(model, q, { 0 }, 1e-3).empty());
}

TEST(TargetRun, SettlingAwayWithAvoidanceButNoIntervalFails)
{
  const Eigen::Vector3d edge = kTarget + Eigen::Vector3d(0.0, 0.04, 0.0);
  const TargetRun r = run([&edge](double t, TargetRunSample& s) {
    s.effector = approach(edge, t);
    s.avoidance_active = true;
  });
  ASSERT_TRUE(r.finished());
  EXPECT_EQ(r.outcome(), TargetOutcome::Failed);
}

TEST(TargetRun, AnOscillationNeverSettlesAndFailsAtTheTimeLimit)
{
  // 1 mm amplitude at 5 Hz around the target: the error would pass as "reached" at times.
  const TargetRun r = run([](double t, TargetRunSample& s) {
    s.effector = kTarget + Eigen::Vector3d(5e-4 * std::sin(2.0 * M_PI * 5.0 * t), 0.0, 0.0);
  });
  ASSERT_TRUE(r.finished());
  EXPECT_EQ(r.outcome(), TargetOutcome::Failed);
  EXPECT_EQ(r.reason(), "no settling within the time limit");
  EXPECT_TRUE(std::isnan(r.settleTime()));
}

TEST(TargetRun, AnEmergencyStopFails)
{
  const TargetRun r = run([](double t, TargetRunSample& s) {
    s.effector = approach(kTarget, t);
    if (t > 0.5)
    {
      s.emergency_stop = true;
      s.zone = Zone::Red;
      s.min_distance = 0.002;
    }
  });
  ASSERT_TRUE(r.finished());
  EXPECT_EQ(r.outcome(), TargetOutcome::Failed);
  EXPECT_EQ(r.reason(), "emergency stop");
  EXPECT_TRUE(r.redZoneEntered());
  EXPECT_DOUBLE_EQ(r.minDistance(), 0.002);
}

TEST(TargetRun, ANonFiniteValueFails)
{
  const TargetRun r = run([](double t, TargetRunSample& s) {
    s.effector = approach(kTarget, t);
    if (t > 0.3)
      s.effector.x() = std::numeric_limits<double>::quiet_NaN();
  });
  ASSERT_TRUE(r.finished());
  EXPECT_EQ(r.outcome(), TargetOutcome::Failed);
  EXPECT_EQ(r.reason(), "non-finite value");
}

TEST(TargetRun, NotFinishedWhileStillMoving)
{
  const TargetRun r = run([](double t, TargetRunSample& s) { s.effector = approach(kTarget, t); }, 0.5);
  EXPECT_FALSE(r.finished());
}

TEST(TargetRun, AbortFailsAnUnfinishedRunWithTheReasonAndKeepsAFinishedOne)
{
  TargetRun unfinished = run([](double t, TargetRunSample& s) { s.effector = approach(kTarget, t); }, 0.5);
  ASSERT_FALSE(unfinished.finished());
  unfinished.abort("never taken");
  EXPECT_TRUE(unfinished.finished());
  EXPECT_EQ(unfinished.outcome(), TargetOutcome::Failed);
  EXPECT_EQ(unfinished.reason(), "never taken");

  TargetRun reached = run([](double t, TargetRunSample& s) { s.effector = approach(kTarget, t); });
  ASSERT_EQ(reached.outcome(), TargetOutcome::Reached);
  reached.abort("too late");
  EXPECT_EQ(reached.outcome(), TargetOutcome::Reached);
  EXPECT_TRUE(reached.reason().empty());
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

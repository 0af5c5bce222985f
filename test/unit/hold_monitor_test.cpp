// The hold decision of the motion control (hold_monitor.h): joint states stale by arrival, the
// guard (avoidance outputs) stale by arrival or by the stamp of the joint state they were
// computed from, or missing; clock skew told from a slow pipeline; recovery when they come back;
// ~require_guard false ignores the guard.
#include <self_collision_avoidance/hold_monitor.h>

#include <gtest/gtest.h>

#include <cmath>

namespace self_collision_avoidance
{
namespace
{
constexpr double kJointStateTimeout = 0.05;
constexpr double kGuardTimeout = 0.05;

void arriveBothAt(HoldMonitor& monitor, double stamp, double time)
{
  monitor.guardOutputArrived(GuardOutput::TaskIntervals, stamp, time);
  monitor.guardOutputArrived(GuardOutput::JointCenter, stamp, time);
}

void arriveBoth(HoldMonitor& monitor, double stamp)
{
  monitor.guardOutputArrived(GuardOutput::TaskIntervals, stamp, stamp);
  monitor.guardOutputArrived(GuardOutput::JointCenter, stamp, stamp);
}

TEST(HoldMonitor, HoldsWithoutJointStates)
{
  HoldMonitor monitor(kJointStateTimeout, kGuardTimeout, true);
  EXPECT_FALSE(monitor.haveJointState());
  const HoldState& s = monitor.update(1.0);
  EXPECT_EQ(s.cause, HoldCause::JointStates);
  EXPECT_TRUE(std::isinf(s.age));
}

TEST(HoldMonitor, HoldsBeforeAnyAvoidanceOutput)
{
  HoldMonitor monitor(kJointStateTimeout, kGuardTimeout, true);
  monitor.jointStateArrived(1.0, 1.0);
  EXPECT_EQ(monitor.update(1.001).cause, HoldCause::Guard);
  EXPECT_TRUE(std::isinf(monitor.state().age));
  // One of the two outputs is not enough.
  monitor.guardOutputArrived(GuardOutput::TaskIntervals, 1.0, 1.0);
  EXPECT_EQ(monitor.update(1.001).cause, HoldCause::Guard);
  monitor.guardOutputArrived(GuardOutput::JointCenter, 1.0, 1.0);
  const HoldState& s = monitor.update(1.001);
  EXPECT_EQ(s.cause, HoldCause::None);
  EXPECT_EQ(s.previous, HoldCause::Guard);
  EXPECT_TRUE(s.changed());
}

TEST(HoldMonitor, GuardStaleByTheStampOfItsJointState)
{
  HoldMonitor monitor(kJointStateTimeout, kGuardTimeout, true);
  monitor.jointStateArrived(2.0, 2.0);
  arriveBoth(monitor, 2.0);
  EXPECT_EQ(monitor.update(2.0 + 0.5 * kGuardTimeout).cause, HoldCause::None);
  EXPECT_FALSE(monitor.state().changed());
  // Joint states go on, the avoidance outputs stop: the guard goes stale after its timeout.
  monitor.jointStateArrived(2.0 + 2.0 * kGuardTimeout, 2.0 + 2.0 * kGuardTimeout);
  const HoldState& s = monitor.update(2.0 + 2.0 * kGuardTimeout);
  EXPECT_EQ(s.cause, HoldCause::Guard);
  EXPECT_TRUE(s.changed());
  EXPECT_NEAR(s.age, 2.0 * kGuardTimeout, 1e-12);
  EXPECT_DOUBLE_EQ(s.timeout, kGuardTimeout);
  // The older of the two outputs counts.
  monitor.guardOutputArrived(GuardOutput::TaskIntervals, 2.0 + 2.0 * kGuardTimeout, 2.0 + 2.0 * kGuardTimeout);
  EXPECT_EQ(monitor.update(2.0 + 2.0 * kGuardTimeout).cause, HoldCause::Guard);
  EXPECT_FALSE(monitor.state().changed());
  monitor.guardOutputArrived(GuardOutput::JointCenter, 2.0 + 2.0 * kGuardTimeout, 2.0 + 2.0 * kGuardTimeout);
  EXPECT_EQ(monitor.update(2.0 + 2.0 * kGuardTimeout).cause, HoldCause::None);
  EXPECT_TRUE(monitor.state().changed());
  // An output older than one seen before does not rejuvenate the guard.
  monitor.guardOutputArrived(GuardOutput::JointCenter, 1.0, 1.0);
  EXPECT_NEAR(monitor.guardAge(2.0 + 2.0 * kGuardTimeout), 0.0, 1e-12);
}

// An avoidance that stopped publishing is noticed by arrival time, even when the stamp of its
// last output lies slightly in the future (within guard_timeout, as a skew below the timeout
// allows): the stamp alone would keep the guard fresh.
TEST(HoldMonitor, GuardStaleByArrivalWhateverItsStamp)
{
  HoldMonitor monitor(kJointStateTimeout, kGuardTimeout, true);
  monitor.jointStateArrived(1.0, 1.0);
  monitor.guardOutputArrived(GuardOutput::TaskIntervals, 1.0 + 0.9 * kGuardTimeout, 1.0);
  monitor.guardOutputArrived(GuardOutput::JointCenter, 1.0 + 0.9 * kGuardTimeout, 1.0);
  EXPECT_EQ(monitor.update(1.0).cause, HoldCause::None);
  const double later = 1.0 + 1.8 * kGuardTimeout;  // stamp age 0.9 timeouts, arrival age 1.8
  monitor.jointStateArrived(later, later);
  const HoldState& s = monitor.update(later);
  EXPECT_EQ(s.cause, HoldCause::Guard);
  EXPECT_NEAR(s.age, 1.8 * kGuardTimeout, 1e-12);
}

// Outputs stamped further in the future than guard_timeout: the stamp cannot be judged, so the
// control holds and says clock skew with its size, rather than moving on a guard it cannot age.
TEST(HoldMonitor, StampsFromTheFutureAreClockSkew)
{
  HoldMonitor monitor(kJointStateTimeout, kGuardTimeout, true);
  monitor.jointStateArrived(1.0, 1.0);
  arriveBothAt(monitor, 1.0 + 1.5, 1.0);
  const HoldState& s = monitor.update(1.0);
  EXPECT_EQ(s.cause, HoldCause::ClockSkew);
  EXPECT_NEAR(s.skew, 1.5, 1e-12);
  EXPECT_DOUBLE_EQ(s.timeout, kGuardTimeout);
  EXPECT_STREQ(holdCauseName(s.cause), "clock skew");
}

// Old stamps that arrive in time: with joint states that arrive stamped as far behind this
// host's clock, the clocks differ (clock skew, its size reported); with joint states stamped on
// time, the pipeline is slow (guard stale).
TEST(HoldMonitor, OldStampsAreSkewOnlyWhenTheJointStatesShowIt)
{
  const double skew = -0.7;  // the driver's clock behind this host's
  HoldMonitor skewed(kJointStateTimeout, kGuardTimeout, true);
  skewed.jointStateArrived(5.0, 5.0 + skew);
  arriveBothAt(skewed, 5.0 + skew, 5.0);
  const HoldState& s = skewed.update(5.0);
  EXPECT_EQ(s.cause, HoldCause::ClockSkew);
  EXPECT_NEAR(s.skew, skew, 1e-12);

  HoldMonitor slow(kJointStateTimeout, kGuardTimeout, true);
  slow.jointStateArrived(5.0, 5.0);
  arriveBothAt(slow, 5.0 + skew, 5.0);
  EXPECT_EQ(slow.update(5.0).cause, HoldCause::Guard);
  EXPECT_DOUBLE_EQ(slow.state().skew, 0.0);
}

// One output from the future among fresh ones (a foreign publisher, a host that stepped its
// clock): not accepted, it holds until the next accepted output arrives; an out-of-order output
// is not accepted either (the caller must not apply either).
TEST(HoldMonitor, AFutureOutputHoldsUntilTheNextAcceptedOneAndIsNotApplied)
{
  HoldMonitor monitor(kJointStateTimeout, kGuardTimeout, true);
  monitor.jointStateArrived(1.0, 1.0);
  arriveBoth(monitor, 1.0);
  EXPECT_EQ(monitor.update(1.0).cause, HoldCause::None);
  EXPECT_FALSE(monitor.guardOutputArrived(GuardOutput::TaskIntervals, 1.001 + 3.0, 1.001));
  EXPECT_EQ(monitor.update(1.001).cause, HoldCause::ClockSkew);
  EXPECT_NEAR(monitor.state().skew, 3.0, 1e-12);
  monitor.jointStateArrived(1.002, 1.002);
  EXPECT_TRUE(monitor.guardOutputArrived(GuardOutput::TaskIntervals, 1.002, 1.002));
  EXPECT_TRUE(monitor.guardOutputArrived(GuardOutput::JointCenter, 1.002, 1.002));
  EXPECT_EQ(monitor.update(1.002).cause, HoldCause::None);
  EXPECT_FALSE(monitor.guardOutputArrived(GuardOutput::TaskIntervals, 1.0015, 1.003));  // out of order
  EXPECT_NEAR(monitor.guardAge(1.003), 0.001, 1e-12);
}

TEST(HoldMonitor, JointStatesComeFirst)
{
  HoldMonitor monitor(kJointStateTimeout, kGuardTimeout, true);
  monitor.jointStateArrived(3.0, 3.0);
  arriveBoth(monitor, 3.0);
  const HoldState& s = monitor.update(3.0 + 3.0 * kJointStateTimeout);
  EXPECT_EQ(s.cause, HoldCause::JointStates);
  EXPECT_NEAR(s.age, 3.0 * kJointStateTimeout, 1e-12);
  EXPECT_DOUBLE_EQ(s.timeout, kJointStateTimeout);
  // At the timeout exactly: not yet stale.
  EXPECT_EQ(monitor.update(3.0 + kJointStateTimeout).cause, HoldCause::None);
}

TEST(HoldMonitor, GuardNotRequired)
{
  HoldMonitor monitor(kJointStateTimeout, kGuardTimeout, false);
  EXPECT_FALSE(monitor.requireGuard());
  monitor.jointStateArrived(1.0, 1.0);
  EXPECT_EQ(monitor.update(1.0).cause, HoldCause::None);
  // Joint states still count.
  EXPECT_EQ(monitor.update(1.0 + 2.0 * kJointStateTimeout).cause, HoldCause::JointStates);
}

TEST(HoldMonitor, EvaluateDoesNotRemember)
{
  HoldMonitor monitor(kJointStateTimeout, kGuardTimeout, true);
  monitor.jointStateArrived(1.0, 1.0);
  arriveBoth(monitor, 1.0);
  EXPECT_EQ(monitor.update(1.0).cause, HoldCause::None);
  EXPECT_EQ(monitor.evaluate(2.0).cause, HoldCause::JointStates);
  EXPECT_EQ(monitor.state().cause, HoldCause::None);
  EXPECT_TRUE(monitor.update(2.0).changed());
}

TEST(HoldMonitor, ResetForgetsArrivals)
{
  HoldMonitor monitor(kJointStateTimeout, kGuardTimeout, true);
  monitor.jointStateArrived(1.0, 1.0);
  arriveBoth(monitor, 1.0);
  EXPECT_EQ(monitor.update(1.0).cause, HoldCause::None);
  monitor.reset();
  EXPECT_FALSE(monitor.haveJointState());
  EXPECT_EQ(monitor.update(1.0).cause, HoldCause::JointStates);
  monitor.jointStateArrived(1.0, 1.0);
  EXPECT_EQ(monitor.update(1.0).cause, HoldCause::Guard);
}

}  // namespace
}  // namespace self_collision_avoidance

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

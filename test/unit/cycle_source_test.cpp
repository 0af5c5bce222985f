// CycleSourceSelector: the motion control cycles on each joint state only while the joint states
// come at the control rate, on the timer otherwise (cycle_source.h).
#include <self_collision_avoidance/cycle_source.h>

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <stdexcept>

namespace sca = self_collision_avoidance;

namespace
{
sca::CycleSourceConfig autoConfig()
{
  sca::CycleSourceConfig config;
  config.control_period = 1e-3;
  config.window = 100;
  return config;
}

// Feeds n arrivals at the given mean period, each late by `late` s with probability p; returns
// the time after the last one.
double feed(sca::CycleSourceSelector& selector, double t, int n, double period, double p = 0.0, double late = 0.0,
            unsigned seed = 3)
{
  std::mt19937 rng(seed);
  std::bernoulli_distribution is_late(p);
  for (int i = 0; i < n; ++i)
  {
    t += period + (is_late(rng) ? late : 0.0);
    selector.jointStateArrived(t);
  }
  return t;
}

// From the joint-state source: the switch back is what these exercise.
sca::CycleSourceSelector onJointStates(double* t)
{
  sca::CycleSourceSelector selector(autoConfig());
  *t = feed(selector, 0.0, 101, 1e-3);
  EXPECT_EQ(selector.source(), sca::CycleSource::JointState);
  return selector;
}
}  // namespace

TEST(CycleSource, AutoStartsOnTheTimerAndCyclesOnJointStatesAtTheControlRate)
{
  sca::CycleSourceSelector selector(autoConfig());
  EXPECT_EQ(selector.source(), sca::CycleSource::Timer);
  double t = feed(selector, 0.0, 50, 1e-3);
  EXPECT_EQ(selector.source(), sca::CycleSource::Timer) << "decided before the window is full";
  t = feed(selector, t, 60, 1e-3);
  EXPECT_EQ(selector.source(), sca::CycleSource::JointState);
  EXPECT_NEAR(selector.meanInterval(), 1e-3, 1e-9);
}

TEST(CycleSource, AFewLateJointStatesKeepTheJointStateSource)
{
  double t = 0.0;
  sca::CycleSourceSelector selector = onJointStates(&t);
  // 2 % late by one period: as a loaded machine delivers them.
  feed(selector, t, 2000, 1e-3, 0.02, 1e-3);
  EXPECT_EQ(selector.source(), sca::CycleSource::JointState);
}

TEST(CycleSource, SlowOrUnevenJointStatesGoToTheTimer)
{
  double t = 0.0;
  {
    sca::CycleSourceSelector selector = onJointStates(&t);
    feed(selector, t, 101, 4e-3);  // a robot publishing at 250 Hz
    EXPECT_EQ(selector.source(), sca::CycleSource::Timer);
  }
  {
    sca::CycleSourceSelector selector = onJointStates(&t);
    feed(selector, t, 1000, 1e-3, 0.3, 1.5e-3);  // 30 % of them late: the mean too long
    EXPECT_EQ(selector.source(), sca::CycleSource::Timer);
  }
  {
    // The right mean, but a fifth of the intervals late (1.6 periods, the others 0.85): uneven.
    sca::CycleSourceSelector selector = onJointStates(&t);
    for (int i = 0; i < 500; ++i)
      selector.jointStateArrived(t += (i % 5 == 0 ? 1.6e-3 : 0.85e-3));
    EXPECT_NEAR(selector.meanInterval(), 1e-3, 1e-5);
    EXPECT_EQ(selector.source(), sca::CycleSource::Timer);
  }
  {
    sca::CycleSourceSelector selector(autoConfig());
    feed(selector, 0.0, 1000, 1e-3, 0.3, 1.5e-3);  // never steady enough to leave the timer
    EXPECT_EQ(selector.source(), sca::CycleSource::Timer);
  }
}

// Each cycle integrates one control period: joint states faster than the control rate must not
// drive the cycle (the joints would move faster than their limits).
TEST(CycleSource, FasterJointStatesNeverDriveTheCycle)
{
  {
    sca::CycleSourceSelector selector(autoConfig());
    feed(selector, 0.0, 1000, 1e-3 / 1.1);  // 1.1 kHz from the start
    EXPECT_EQ(selector.source(), sca::CycleSource::Timer);
  }
  double t = 0.0;
  {
    sca::CycleSourceSelector selector = onJointStates(&t);
    feed(selector, t, 1000, 1e-3 / 1.06);  // 6 % faster
    EXPECT_EQ(selector.source(), sca::CycleSource::Timer);
  }
  {
    sca::CycleSourceSelector selector = onJointStates(&t);
    feed(selector, t, 1000, 1e-3 / 1.01);  // 1 %: a clock's drift
    EXPECT_EQ(selector.source(), sca::CycleSource::JointState);
  }
  {
    sca::CycleSourceSelector selector(autoConfig());
    feed(selector, 0.0, 1000, 0.5e-3);  // twice the control rate: the timer paces the commands
    EXPECT_EQ(selector.source(), sca::CycleSource::Timer);
  }
}

TEST(CycleSource, BackToJointStatesWhenTheRateRecovers)
{
  sca::CycleSourceSelector selector(autoConfig());
  double t = feed(selector, 0.0, 200, 10e-3);
  ASSERT_EQ(selector.source(), sca::CycleSource::Timer);
  bool changed = false;
  for (int i = 0; i < 200; ++i)
    changed = selector.jointStateArrived(t += 1e-3) || changed;
  EXPECT_TRUE(changed);
  EXPECT_EQ(selector.source(), sca::CycleSource::JointState);
}

TEST(CycleSource, FixedModesNeverChange)
{
  sca::CycleSourceConfig config = autoConfig();
  config.mode = sca::CycleSourceConfig::Mode::Timer;
  sca::CycleSourceSelector timer(config);
  feed(timer, 0.0, 500, 1e-3);
  EXPECT_EQ(timer.source(), sca::CycleSource::Timer);
  config.mode = sca::CycleSourceConfig::Mode::JointState;
  sca::CycleSourceSelector joint_state(config);
  feed(joint_state, 0.0, 500, 20e-3);
  EXPECT_EQ(joint_state.source(), sca::CycleSource::JointState);
}

TEST(CycleSource, TimeGoingBackAndNonFiniteTimesGiveNoInterval)
{
  sca::CycleSourceSelector selector(autoConfig());
  feed(selector, 100.0, 101, 1e-3);
  ASSERT_EQ(selector.source(), sca::CycleSource::JointState);
  EXPECT_FALSE(selector.jointStateArrived(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(selector.jointStateArrived(1.0));  // a restarted clock: no negative interval
  EXPECT_EQ(selector.source(), sca::CycleSource::JointState);
  // From the new time on, the intervals count as before (no -99 s interval in the window).
  feed(selector, 1.0, 500, 1e-3);
  EXPECT_EQ(selector.source(), sca::CycleSource::JointState);
  EXPECT_NEAR(selector.meanInterval(), 1e-3, 1e-9);
}

TEST(CycleSource, BadConfigAndModeNamesAreRefused)
{
  sca::CycleSourceConfig config = autoConfig();
  config.control_period = 0.0;
  EXPECT_THROW(sca::CycleSourceSelector{config}, std::invalid_argument);
  config = autoConfig();
  config.window = 0;
  EXPECT_THROW(sca::CycleSourceSelector{config}, std::invalid_argument);
  config = autoConfig();
  config.rate_tolerance = 1.5;
  EXPECT_THROW(sca::CycleSourceSelector{config}, std::invalid_argument);
  EXPECT_EQ(sca::parseCycleSourceMode("auto", "~cycle"), sca::CycleSourceConfig::Mode::Auto);
  EXPECT_EQ(sca::parseCycleSourceMode("timer", "~cycle"), sca::CycleSourceConfig::Mode::Timer);
  EXPECT_EQ(sca::parseCycleSourceMode("joint_state", "~cycle"), sca::CycleSourceConfig::Mode::JointState);
  try
  {
    sca::parseCycleSourceMode("fast", "~cycle_on_joint_state");
    FAIL() << "accepted";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("~cycle_on_joint_state"), std::string::npos) << e.what();
  }
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

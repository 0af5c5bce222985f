// The lockstep protocol (lockstep.h): the simulator advances only on the command of the current
// step; the motion control steps once per stamp, when the joint state, the joint center and the
// task intervals of that stamp are all there, in any order of arrival, and re-sends on a
// re-published joint state.
#include <self_collision_avoidance/lockstep.h>

#include <gtest/gtest.h>

#include <stdexcept>

namespace self_collision_avoidance
{
namespace
{
using Action = LockstepTrigger::Action;

TEST(LockstepClock, AdvancesOnlyOnTheCommandOfTheCurrentStep)
{
  LockstepClock clock(1000, 10);
  EXPECT_EQ(clock.now(), 1000);
  EXPECT_FALSE(clock.commandArrived());
  EXPECT_FALSE(clock.offer(990));   // stale
  EXPECT_FALSE(clock.offer(1010));  // not yet
  EXPECT_FALSE(clock.commandArrived());
  EXPECT_TRUE(clock.offer(1000));
  EXPECT_FALSE(clock.offer(1000));  // a duplicate
  EXPECT_TRUE(clock.commandArrived());
  clock.advance();
  EXPECT_EQ(clock.now(), 1010);
  EXPECT_EQ(clock.steps(), 1);
  EXPECT_FALSE(clock.commandArrived());
  EXPECT_FALSE(clock.offer(1000));  // the old step's command again
  EXPECT_TRUE(clock.offer(1010));
}

TEST(LockstepClock, RefusesBadArguments)
{
  EXPECT_THROW(LockstepClock(0, 10), std::invalid_argument);
  EXPECT_THROW(LockstepClock(10, 0), std::invalid_argument);
  EXPECT_THROW(LockstepClock(10, -1), std::invalid_argument);
}

TEST(LockstepTrigger, StepsOnceAllInputsOfOneStampAreThere)
{
  LockstepTrigger trigger;
  EXPECT_EQ(trigger.jointState(100), Action::Wait);
  EXPECT_EQ(trigger.jointCenter(100), Action::Wait);
  EXPECT_EQ(trigger.taskIntervals(100), Action::Step);
  EXPECT_EQ(trigger.lastStepped(), 100);
  // Duplicated avoidance outputs of the same stamp do not step again.
  EXPECT_EQ(trigger.taskIntervals(100), Action::Wait);
  EXPECT_EQ(trigger.jointCenter(100), Action::Wait);
  // A re-published joint state of the stepped stamp: re-send.
  EXPECT_EQ(trigger.jointState(100), Action::Resend);
}

TEST(LockstepTrigger, AnyOrderOfArrival)
{
  LockstepTrigger trigger;
  EXPECT_EQ(trigger.taskIntervals(200), Action::Wait);
  EXPECT_EQ(trigger.jointCenter(200), Action::Wait);
  EXPECT_EQ(trigger.jointState(200), Action::Step);
  EXPECT_EQ(trigger.jointCenter(210), Action::Wait);
  EXPECT_EQ(trigger.jointState(210), Action::Wait);
  EXPECT_EQ(trigger.taskIntervals(210), Action::Step);
}

TEST(LockstepTrigger, MismatchedStampsWait)
{
  LockstepTrigger trigger;
  EXPECT_EQ(trigger.jointState(300), Action::Wait);
  EXPECT_EQ(trigger.jointCenter(290), Action::Wait);   // of an older joint state
  EXPECT_EQ(trigger.taskIntervals(300), Action::Wait);
  EXPECT_EQ(trigger.jointCenter(300), Action::Step);
  EXPECT_EQ(trigger.jointState(290), Action::Wait);    // older than the stepped one: ignored
  EXPECT_EQ(trigger.stamp(), 300);
}

}  // namespace
}  // namespace self_collision_avoidance

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

// SCA_WALL_THROTTLE's decision (include/self_collision_avoidance/ros/wall_throttle.h): the first
// message of a call site at once, then at most one per period of wall clock. Times are given, so
// no clock is read here.
#include <self_collision_avoidance/ros/wall_throttle.h>

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>

namespace sca = self_collision_avoidance;

namespace
{
constexpr std::int64_t kSecond = 1000000000;  // ns

TEST(WallThrottle, FirstMessageAtOnceThenAtMostOncePerPeriod)
{
  std::atomic<std::int64_t> last{ 0 };
  const std::int64_t t0 = 5 * kSecond;
  EXPECT_TRUE(sca::wallThrottleDue(last, t0, 1.0));
  EXPECT_FALSE(sca::wallThrottleDue(last, t0, 1.0));
  EXPECT_FALSE(sca::wallThrottleDue(last, t0 + kSecond - 1, 1.0));
  EXPECT_TRUE(sca::wallThrottleDue(last, t0 + kSecond, 1.0));
  EXPECT_FALSE(sca::wallThrottleDue(last, t0 + kSecond + 1, 1.0));
  // A long silence: the next one is due at once.
  EXPECT_TRUE(sca::wallThrottleDue(last, t0 + 100 * kSecond, 1.0));
  EXPECT_EQ(last.load(), t0 + 100 * kSecond);
}

TEST(WallThrottle, CallSitesAreThrottledEachOnItsOwn)
{
  std::atomic<std::int64_t> a{ 0 }, b{ 0 };
  EXPECT_TRUE(sca::wallThrottleDue(a, kSecond, 1.0));
  EXPECT_TRUE(sca::wallThrottleDue(b, kSecond, 1.0));
  EXPECT_FALSE(sca::wallThrottleDue(a, kSecond + kSecond / 2, 1.0));
  EXPECT_TRUE(sca::wallThrottleDue(b, kSecond + kSecond / 2, 0.5));
}
}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

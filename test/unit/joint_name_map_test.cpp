// JointNameMap: joint-state arrays in any order, with extra joints, to the model's q; every bad
// input refused with an error naming it; the steady state does not allocate.
#include "allocation_counter.h"
#include <self_collision_avoidance/joint_name_map.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

using self_collision_avoidance::JointNameMap;
using self_collision_avoidance::KinematicModel;
using ::testing::HasSubstr;


namespace
{
class JointNameMapTest : public ::testing::Test
{
protected:
  JointNameMapTest() : model_(KinematicModel::fromUrdfFile(std::string(SCA_SOURCE_DIR) + "/test/data/test_robot.urdf"))
  {
    for (const auto& dof : model_.dofs())
      names_.push_back(dof.name);
    for (int i = 0; i < model_.dofCount(); ++i)
      positions_.push_back(0.01 * (i + 1));  // distinct values, so a mix-up shows
  }

  // The expected q: position of DOF i is 0.01 * (i + 1).
  Eigen::VectorXd expected() const
  {
    Eigen::VectorXd q(model_.dofCount());
    for (int i = 0; i < model_.dofCount(); ++i)
      q[i] = 0.01 * (i + 1);
    return q;
  }

  KinematicModel model_;
  std::vector<std::string> names_;
  std::vector<double> positions_;
};
}  // namespace

TEST_F(JointNameMapTest, ReadsTheModelOrder)
{
  JointNameMap map(model_);
  Eigen::VectorXd q;
  std::string error;
  ASSERT_TRUE(map.read(names_, positions_, q, error)) << error;
  EXPECT_EQ(q, expected());
}

TEST_F(JointNameMapTest, ReadsAnyOrderAndNewOrdersInTurn)
{
  JointNameMap map(model_);
  std::mt19937 rng(42);
  Eigen::VectorXd q;
  std::string error;
  // Changing the order from one call to the next must not reuse a stale mapping.
  for (int trial = 0; trial < 20; ++trial)
  {
    std::vector<std::size_t> order(names_.size());
    for (std::size_t i = 0; i < order.size(); ++i)
      order[i] = i;
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<std::string> names;
    std::vector<double> positions;
    for (std::size_t i : order)
    {
      names.push_back(names_[i]);
      positions.push_back(positions_[i]);
    }
    ASSERT_TRUE(map.read(names, positions, q, error)) << error;
    EXPECT_EQ(q, expected()) << "trial " << trial;
    // The same order again (cached mapping), with new values.
    for (double& position : positions)
      position *= 2.0;
    ASSERT_TRUE(map.read(names, positions, q, error)) << error;
    EXPECT_EQ(q, 2.0 * expected()) << "trial " << trial;
  }
}

TEST_F(JointNameMapTest, IgnoresJointsTheModelDoesNotHave)
{
  JointNameMap map(model_);
  std::vector<std::string> names = names_;
  std::vector<double> positions = positions_;
  // Extra joints (a mimic joint of the model, a joint of another robot), one with NaN: not ours.
  names.insert(names.begin() + 2, "gripper_finger");
  positions.insert(positions.begin() + 2, std::numeric_limits<double>::quiet_NaN());
  names.push_back("finger_right");
  positions.push_back(5.0);
  Eigen::VectorXd q;
  std::string error;
  ASSERT_TRUE(map.read(names, positions, q, error)) << error;
  EXPECT_EQ(q, expected());
}

TEST_F(JointNameMapTest, RefusesAMissingJointNamingIt)
{
  JointNameMap map(model_);
  std::vector<std::string> names = names_;
  std::vector<double> positions = positions_;
  const int wrist = model_.dofIndex("wrist");
  names.erase(names.begin() + wrist);
  positions.erase(positions.begin() + wrist);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(model_.dofCount(), 7.0);
  std::string error;
  EXPECT_FALSE(map.read(names, positions, q, error));
  EXPECT_THAT(error, HasSubstr("'wrist'"));
  EXPECT_THAT(error, HasSubstr("missing"));
  EXPECT_EQ(q, Eigen::VectorXd::Constant(model_.dofCount(), 7.0)) << "q changed on failure";
}

TEST_F(JointNameMapTest, RefusesANonFinitePositionNamingTheJoint)
{
  JointNameMap map(model_);
  Eigen::VectorXd q;
  std::string error;
  ASSERT_TRUE(map.read(names_, positions_, q, error)) << error;
  const Eigen::VectorXd before = q;
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()})
  {
    std::vector<double> positions = positions_;
    positions[model_.dofIndex("elbow")] = bad;
    error.clear();
    EXPECT_FALSE(map.read(names_, positions, q, error));
    EXPECT_THAT(error, HasSubstr("'elbow'"));
    EXPECT_EQ(q, before) << "q changed on failure";
  }
}

TEST_F(JointNameMapTest, RefusesALengthMismatch)
{
  JointNameMap map(model_);
  std::vector<double> positions = positions_;
  positions.pop_back();
  Eigen::VectorXd q;
  std::string error;
  EXPECT_FALSE(map.read(names_, positions, q, error));
  EXPECT_THAT(error, HasSubstr(std::to_string(names_.size()) + " joint names"));
  EXPECT_THAT(error, HasSubstr(std::to_string(positions.size()) + " positions"));
  // No positions at all (a JointState with velocities only).
  EXPECT_FALSE(map.read(names_, {}, q, error));
}

TEST_F(JointNameMapTest, RefusesARepeatedJoint)
{
  JointNameMap map(model_);
  std::vector<std::string> names = names_;
  std::vector<double> positions = positions_;
  names.push_back("turn");
  positions.push_back(0.5);
  Eigen::VectorXd q;
  std::string error;
  EXPECT_FALSE(map.read(names, positions, q, error));
  EXPECT_THAT(error, HasSubstr("'turn'"));
}

TEST_F(JointNameMapTest, RecoversAfterAnError)
{
  JointNameMap map(model_);
  Eigen::VectorXd q;
  std::string error;
  std::vector<std::string> names(names_.begin() + 1, names_.end());
  std::vector<double> positions(positions_.begin() + 1, positions_.end());
  EXPECT_FALSE(map.read(names, positions, q, error));
  ASSERT_TRUE(map.read(names_, positions_, q, error)) << error;
  EXPECT_EQ(q, expected());
}

TEST_F(JointNameMapTest, SteadyStateDoesNotAllocate)
{
#if !SCA_COUNT_ALLOCATIONS
  GTEST_SKIP() << "allocation counting is off under the address sanitizer";
#else
  JointNameMap map(model_);
  std::vector<std::string> names(names_.rbegin(), names_.rend());
  std::vector<double> positions(positions_.rbegin(), positions_.rend());
  Eigen::VectorXd q;
  std::string error;
  ASSERT_TRUE(map.read(names, positions, q, error));  // builds the mapping, sizes q
  sca_test::startCountingAllocations();
  bool ok = true;
  for (int i = 0; i < 100; ++i)
    ok = map.read(names, positions, q, error) && ok;
  sca_test::stopCountingAllocations();
  EXPECT_TRUE(ok);
  EXPECT_EQ(sca_test::g_allocations.load(), 0);
  // The counter counts: a new order rebuilds the mapping, which allocates.
  std::swap(names[0], names[1]);
  std::swap(positions[0], positions[1]);
  sca_test::startCountingAllocations();
  ok = map.read(names, positions, q, error);
  sca_test::stopCountingAllocations();
  EXPECT_TRUE(ok);
  EXPECT_GT(sca_test::g_allocations.load(), 0);
#endif
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

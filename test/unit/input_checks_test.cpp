// Input checks (bad input): the input_checks section, the target and stamp checks and
// the joint-state checks of JointNameMap (limits, stamp order). Each refusal names the field.
#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/input_checks.h>
#include <self_collision_avoidance/joint_name_map.h>
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/robot_config.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
namespace
{
using ::testing::HasSubstr;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(InputChecksConfigTest, ShippedValuesAndDefaults)
{
  const InputChecks defaults = parseInputChecks(YAML::Node(), "input_checks");
  const YAML::Node shipped = loadYamlFile(std::string(SCA_SOURCE_DIR) + "/config/humanoid.yaml");
  ASSERT_TRUE(shipped["input_checks"].IsMap()) << "config/humanoid.yaml has no input_checks section";
  const InputChecks read = parseInputChecks(shipped["input_checks"], "input_checks");
  // The struct's defaults are the shipped values (a robot YAML without the section gets them).
  EXPECT_EQ(read.joint_limit_tolerance, defaults.joint_limit_tolerance);
  EXPECT_EQ(read.max_target_distance, defaults.max_target_distance);
  EXPECT_EQ(read.max_stamp_offset, defaults.max_stamp_offset);
  const InputChecks custom =
      parseInputChecks(YAML::Load("{joint_limit_tolerance: 0.02, max_target_distance: 2, max_stamp_offset: 1}"), "x");
  EXPECT_EQ(custom.joint_limit_tolerance, 0.02);
  EXPECT_EQ(custom.max_target_distance, 2.0);
  EXPECT_EQ(custom.max_stamp_offset, 1.0);
}

TEST(InputChecksConfigTest, BadEntriesAreNamed)
{
  auto error = [](const std::string& text) {
    try
    {
      parseInputChecks(YAML::Load(text), "input_checks");
    }
    catch (const ConfigError& e)
    {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error("{max_target_distance: 0}"), HasSubstr("input_checks.max_target_distance: must be > 0"));
  EXPECT_THAT(error("{max_stamp_offset: -1}"), HasSubstr("input_checks.max_stamp_offset: must be > 0"));
  EXPECT_THAT(error("{joint_limit_tolerance: abc}"), HasSubstr("input_checks.joint_limit_tolerance"));
  EXPECT_THAT(error("{max_target_distanse: 1}"), HasSubstr("input_checks.max_target_distanse: unknown key"));
  EXPECT_THAT(error("[1, 2]"), HasSubstr("input_checks"));
}

TEST(InputChecksTest, TargetPointsMustBeFiniteAndNear)
{
  std::string error;
  EXPECT_TRUE(checkFinitePoint(Eigen::Vector3d(0.3, 0.2, 1.0), error));
  EXPECT_FALSE(checkFinitePoint(Eigen::Vector3d(kNan, 0.2, 1.0), error));
  EXPECT_THAT(error, HasSubstr("not finite"));
  EXPECT_FALSE(checkFinitePoint(Eigen::Vector3d(0.3, kInf, 1.0), error));
  EXPECT_FALSE(checkFinitePoint(Eigen::Vector3d(0.3, 0.2, -kInf), error));

  const Eigen::Vector3d effector(0.3, 0.2, 1.0);
  EXPECT_TRUE(checkTargetDistance(effector + Eigen::Vector3d(4.9, 0, 0), effector, 5.0, error));
  EXPECT_FALSE(checkTargetDistance(Eigen::Vector3d(100.0, 0.0, 1.0), effector, 5.0, error));
  EXPECT_THAT(error, HasSubstr("max_target_distance"));
  EXPECT_FALSE(checkTargetDistance(Eigen::Vector3d(kNan, 0.0, 1.0), effector, 5.0, error)) << "NaN is never near";
}

TEST(InputChecksTest, StampsFarFromNowAreRefused)
{
  std::string error;
  const double now = 1000.0;
  EXPECT_TRUE(checkStamp(0.0, now, 10.0, error)) << "stamp 0: now";
  EXPECT_TRUE(checkStamp(now - 9.9, now, 10.0, error));
  EXPECT_TRUE(checkStamp(now + 9.9, now, 10.0, error));
  EXPECT_FALSE(checkStamp(now - 3600.0, now, 10.0, error));
  EXPECT_THAT(error, HasSubstr("before now"));
  EXPECT_THAT(error, HasSubstr("header.stamp"));
  EXPECT_FALSE(checkStamp(now + 3600.0, now, 10.0, error));
  EXPECT_THAT(error, HasSubstr("after now"));
}

class JointStateChecksTest : public ::testing::Test
{
protected:
  JointStateChecksTest() : model_(KinematicModel::fromUrdfFile(std::string(SCA_SOURCE_DIR) + "/test/data/test_robot.urdf"))
  {
    for (const auto& dof : model_.dofs())
    {
      names_.push_back(dof.name);
      // inside the limits (or 0 for a continuous joint)
      positions_.push_back(std::isfinite(dof.lower) ? 0.5 * (dof.lower + dof.upper) : 0.0);
    }
  }
  int limitedDof() const
  {
    for (int i = 0; i < model_.dofCount(); ++i)
      if (std::isfinite(model_.dofs()[i].upper))
        return i;
    return -1;
  }

  KinematicModel model_;
  std::vector<std::string> names_;
  std::vector<double> positions_;
};

TEST_F(JointStateChecksTest, PositionsOutsideTheLimitsAreRefusedWhenAsked)
{
  const int d = limitedDof();
  ASSERT_GE(d, 0) << "the test robot needs a DOF with limits";
  const Dof& dof = model_.dofs()[d];
  JointNameMap map(model_);
  Eigen::VectorXd q;
  std::string error;
  std::vector<double> positions = positions_;
  positions[d] = dof.upper + 1.0;
  EXPECT_TRUE(map.read(names_, positions, q, error)) << "off by default";
  map.setLimitTolerance(0.01);
  EXPECT_FALSE(map.read(names_, positions, q, error));
  EXPECT_THAT(error, HasSubstr("'" + dof.name + "'"));
  EXPECT_THAT(error, HasSubstr("outside its limits"));
  positions[d] = dof.lower - 1.0;
  EXPECT_FALSE(map.read(names_, positions, q, error));
  // Within the tolerance: accepted (the motion control clamps it into the limits).
  positions[d] = dof.upper + 0.005;
  ASSERT_TRUE(map.read(names_, positions, q, error)) << error;
  EXPECT_EQ(q[d], dof.upper + 0.005);
  // Infinite positions are refused as non-finite, not as out of range only.
  positions[d] = kInf;
  EXPECT_FALSE(map.read(names_, positions, q, error));
  EXPECT_THAT(error, HasSubstr("non-finite"));
}

TEST_F(JointStateChecksTest, OutOfOrderAndRepeatedStampsAreRefused)
{
  JointNameMap map(model_);
  Eigen::VectorXd q;
  std::string error;
  ASSERT_TRUE(map.read(names_, positions_, 10.0, q, error)) << error;
  ASSERT_TRUE(map.read(names_, positions_, 10.001, q, error)) << error;
  EXPECT_FALSE(map.read(names_, positions_, 10.001, q, error));
  EXPECT_THAT(error, HasSubstr("repeats"));
  EXPECT_FALSE(map.read(names_, positions_, 9.0, q, error));
  EXPECT_THAT(error, HasSubstr("before the last accepted"));
  // A refused message does not move the reference forward: 10.0005 is still too old.
  EXPECT_FALSE(map.read(names_, positions_, 10.0005, q, error));
  // Stamp 0 is not checked (a hand-published message).
  EXPECT_TRUE(map.read(names_, positions_, 0.0, q, error)) << error;
  EXPECT_TRUE(map.read(names_, positions_, 10.002, q, error)) << error;
  // A message refused for its content does not take its stamp: the same stamp with good content
  // is accepted.
  std::vector<double> bad = positions_;
  bad[0] = kNan;
  EXPECT_FALSE(map.read(names_, bad, 10.003, q, error));
  EXPECT_TRUE(map.read(names_, positions_, 10.003, q, error)) << error;
  // After resetStamp (the clock jumped back) earlier stamps are accepted again.
  map.resetStamp();
  EXPECT_TRUE(map.read(names_, positions_, 1.0, q, error)) << error;
}

TEST_F(JointStateChecksTest, RefusalsLeaveQUnchanged)
{
  JointNameMap map(model_);
  map.setLimitTolerance(0.01);
  Eigen::VectorXd q;
  std::string error;
  ASSERT_TRUE(map.read(names_, positions_, 1.0, q, error)) << error;
  const Eigen::VectorXd good = q;
  std::vector<std::vector<std::string>> names_cases;
  std::vector<std::string> missing(names_.begin() + 1, names_.end());
  std::vector<std::string> unknown = names_;
  unknown[0] = "no_such_joint";
  const std::vector<std::vector<double>> position_cases = {
      std::vector<double>(positions_.size() - 1, 0.0),  // length mismatch
      std::vector<double>(positions_.size(), kNan),
      std::vector<double>(positions_.size(), -kInf),
      std::vector<double>(positions_.size(), 1e6)};      // outside the limits
  for (const auto& p : position_cases)
  {
    EXPECT_FALSE(map.read(names_, p, 2.0, q, error));
    EXPECT_EQ(q, good);
  }
  EXPECT_FALSE(map.read(missing, std::vector<double>(missing.size(), 0.0), 2.0, q, error));
  EXPECT_THAT(error, HasSubstr("missing"));
  EXPECT_EQ(q, good);
  EXPECT_FALSE(map.read(unknown, positions_, 2.0, q, error));
  EXPECT_THAT(error, HasSubstr("'" + names_[0] + "' is missing"));
  EXPECT_EQ(q, good);
}

}  // namespace
}  // namespace self_collision_avoidance

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

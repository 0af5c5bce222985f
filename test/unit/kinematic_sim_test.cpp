// The kinematic simulator's integrator: an exact, limit-respecting first-order position servo
// that holds on emergency stop, before the first command and when commands stop arriving.
#include <self_collision_avoidance/simulation/kinematic_sim.h>
#include <self_collision_avoidance/robot_config.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>

namespace self_collision_avoidance
{
namespace
{
const std::string kUrdf = std::string(SCA_SOURCE_DIR) + "/urdf/humanoid.urdf";
const std::string kYaml = std::string(SCA_SOURCE_DIR) + "/config/humanoid.yaml";

class KinematicSimTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    model_ = std::make_shared<const KinematicModel>(KinematicModel::fromUrdfFile(kUrdf));
    yaml_ = loadYamlFile(kYaml);
    rest_ = parseRobotConfig(yaml_, *model_).rest_posture;
    config_ = parseKinematicSimConfig(yaml_["simulation"], "simulation");
    sim_ = std::make_unique<KinematicSim>(model_, config_, rest_);
    lower_ = model_->lowerLimits();
    upper_ = model_->upperLimits();
    vmax_ = model_->velocityLimits();
    dt_ = 1.0 / config_.rate;
  }

  bool command(const Eigen::VectorXd& q)
  {
    std::string error;
    return sim_->setCommand(q, time_, error);
  }
  void step()
  {
    time_ += dt_;
    sim_->step(time_);
  }

  std::shared_ptr<const KinematicModel> model_;
  YAML::Node yaml_;
  Eigen::VectorXd rest_;
  KinematicSimConfig config_;
  std::unique_ptr<KinematicSim> sim_;
  Eigen::VectorXd lower_, upper_, vmax_;
  double dt_ = 0.0;
  double time_ = 10.0;
};

TEST_F(KinematicSimTest, StartsAtTheInitialPostureAndHoldsWithoutCommands)
{
  EXPECT_EQ(sim_->positions(), rest_);
  sim_->step(time_);  // starts the clock
  for (int k = 0; k < 10; ++k)
    step();
  EXPECT_EQ(sim_->positions(), rest_);
  EXPECT_EQ(sim_->status(), SimStatus::NoCommand);
  EXPECT_TRUE(sim_->velocities().isZero(0.0));
}

TEST_F(KinematicSimTest, FollowsAnAdmissibleCommandExactlyInOneStep)
{
  sim_->step(time_);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int k = 0; k < 200; ++k)
  {
    Eigen::VectorXd q = sim_->positions();
    for (int i = 0; i < q.size(); ++i)
      q[i] = std::min(std::max(q[i] + 0.99 * vmax_[i] * dt_ * unit(rng), lower_[i]), upper_[i]);
    ASSERT_TRUE(command(q));
    const Eigen::VectorXd before = sim_->positions();
    step();
    ASSERT_EQ(sim_->status(), SimStatus::Following);
    ASSERT_LT((sim_->positions() - q).cwiseAbs().maxCoeff(), 1e-15);
    ASSERT_LT((sim_->velocities() - (q - before) / dt_).cwiseAbs().maxCoeff(), 1e-9);
    // A second step on the same command moves nothing further.
    step();
    ASSERT_LT((sim_->positions() - q).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST_F(KinematicSimTest, NeverLeavesTheLimitsWhateverIsCommanded)
{
  sim_->step(time_);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int k = 0; k < 2000; ++k)
  {
    if (k % 50 == 0)
    {
      Eigen::VectorXd q(rest_.size());
      for (int i = 0; i < q.size(); ++i)
        q[i] = 200.0 * unit(rng);  // far outside most limits
      ASSERT_TRUE(command(q));
    }
    const Eigen::VectorXd before = sim_->positions();
    step();
    const Eigen::VectorXd& q = sim_->positions();
    for (int i = 0; i < q.size(); ++i)
    {
      ASSERT_GE(q[i], lower_[i]);
      ASSERT_LE(q[i], upper_[i]);
      ASSERT_LE(std::abs(q[i] - before[i]), vmax_[i] * dt_ * (1 + 1e-12));
    }
  }
}

TEST_F(KinematicSimTest, HoldsOnEmergencyStopAndResumesWhenReleased)
{
  sim_->step(time_);
  Eigen::VectorXd goal = rest_;
  const int elbow = model_->dofIndex("l_elbow");
  goal[elbow] = -1.5;
  sim_->setEmergencyStop(true);
  for (int k = 0; k < 100; ++k)
  {
    ASSERT_TRUE(command(goal));
    step();
    ASSERT_EQ(sim_->positions(), rest_);
    ASSERT_EQ(sim_->status(), SimStatus::EmergencyStop);
  }
  sim_->setEmergencyStop(false);
  ASSERT_TRUE(command(goal));
  step();
  EXPECT_EQ(sim_->status(), SimStatus::Following);
  EXPECT_NEAR(sim_->positions()[elbow], rest_[elbow] - vmax_[elbow] * dt_, 1e-12);
}

TEST_F(KinematicSimTest, HoldsWhenCommandsStopArriving)
{
  sim_->step(time_);
  Eigen::VectorXd goal = rest_;
  const int yaw = model_->dofIndex("walk_x");
  goal[yaw] = 50.0;  // many steps away
  ASSERT_TRUE(command(goal));
  const int steps = static_cast<int>(std::floor(config_.command_timeout / dt_)) + 20;
  double last = rest_[yaw];
  bool held = false;
  for (int k = 0; k < steps; ++k)
  {
    step();
    if (sim_->status() == SimStatus::CommandTimedOut)
    {
      held = true;
      EXPECT_EQ(sim_->positions()[yaw], last);
      EXPECT_GE(k + 1, static_cast<int>(config_.command_timeout / dt_) - 1);
    }
    last = sim_->positions()[yaw];
  }
  EXPECT_TRUE(held);
  EXPECT_GT(last, rest_[yaw]);
}

TEST_F(KinematicSimTest, RefusesBadCommandsAndKeepsThePreviousOne)
{
  sim_->step(time_);
  Eigen::VectorXd goal = rest_;
  goal[model_->dofIndex("head_yaw")] = 0.001;
  ASSERT_TRUE(command(goal));
  std::string error;
  Eigen::VectorXd bad = goal;
  bad[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(sim_->setCommand(bad, time_, error));
  EXPECT_NE(error.find("non-finite"), std::string::npos);
  EXPECT_FALSE(sim_->setCommand(Eigen::VectorXd::Zero(3), time_, error));
  EXPECT_NE(error.find("3 positions"), std::string::npos);
  step();
  EXPECT_LT((sim_->positions() - goal).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_TRUE(sim_->positions().allFinite());
}

TEST_F(KinematicSimTest, TimeThatDoesNotAdvanceMovesNothing)
{
  sim_->step(time_);
  Eigen::VectorXd goal = rest_;
  goal[model_->dofIndex("head_yaw")] = 0.001;
  ASSERT_TRUE(command(goal));
  sim_->step(time_);
  sim_->step(time_ - 1.0);
  sim_->step(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(sim_->positions(), rest_);
}

TEST_F(KinematicSimTest, ConfigAndPostureErrorsNameTheEntry)
{
  YAML::Node sim = YAML::Clone(yaml_["simulation"]);
  sim["rate"] = 0.0;
  try
  {
    parseKinematicSimConfig(sim, "simulation");
    FAIL() << "no error";
  }
  catch (const ConfigError& e)
  {
    EXPECT_NE(std::string(e.what()).find("simulation.rate: must be > 0"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parseKinematicSimConfig(YAML::Node(), "simulation"), ConfigError);

  YAML::Node posture = YAML::Load("{l_elbow: -1.0, head_yaw: 0.2}");
  const Eigen::VectorXd q = parsePosture(posture, *model_, rest_, "initial_posture");
  EXPECT_EQ(q[model_->dofIndex("l_elbow")], -1.0);
  EXPECT_EQ(q[model_->dofIndex("head_yaw")], 0.2);
  EXPECT_EQ(q[model_->dofIndex("r_elbow")], rest_[model_->dofIndex("r_elbow")]);
  for (const auto& bad : {std::make_pair("{no_joint: 0.0}", "initial_posture.no_joint: unknown DOF"),
                          std::make_pair("{l_elbow: 1.0}", "initial_posture.l_elbow: 1 is outside the joint limits"),
                          std::make_pair("{l_elbow: abc}", "initial_posture.l_elbow: must be a number")})
  {
    try
    {
      parsePosture(YAML::Load(bad.first), *model_, rest_, "initial_posture");
      ADD_FAILURE() << "no error for " << bad.first;
    }
    catch (const ConfigError& e)
    {
      EXPECT_NE(std::string(e.what()).find(bad.second), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(KinematicSim(model_, config_, Eigen::VectorXd::Constant(rest_.size(), 100.0)), std::invalid_argument);
}

}  // namespace
}  // namespace self_collision_avoidance

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

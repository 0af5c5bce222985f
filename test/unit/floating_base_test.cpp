// Real humanoid URDFs in the core: the virtual planar base of a floating root (kinematics.h,
// PlanarBase), point frames for effectors, the robot YAML entries that ask for them, joint
// commands that leave the measured-only DOFs out, and a motion control that never moves them.
// The robot is the Unitree H1 fixture (test/data/h1, floating base, arms ending at the elbow).
#include <self_collision_avoidance/joint_name_map.h>
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/motion_control.h>
#include <self_collision_avoidance/robot_config.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>

namespace sca = self_collision_avoidance;
using ::testing::HasSubstr;

namespace
{
const std::string kSourceDir = SCA_SOURCE_DIR;
const std::string kH1Urdf = kSourceDir + "/test/data/h1/h1.urdf";
const std::string kH1Config = kSourceDir + "/test/data/h1/h1.yaml";

std::string readFile(const std::string& path)
{
  std::ifstream file(path);
  std::stringstream content;
  content << file.rdbuf();
  return content.str();
}

sca::ModelExtensions planarBase(double height)
{
  sca::ModelExtensions ext;
  ext.planar_base = sca::PlanarBase();
  ext.planar_base->height = height;
  return ext;
}

// d(link origin)/dq by central differences, against pointJacobian.
void expectJacobianMatchesFiniteDifferences(const sca::KinematicModel& model, int link, const Eigen::VectorXd& q)
{
  sca::KinematicState state = model.makeState();
  model.forwardKinematics(q, state);
  Eigen::MatrixXd J(3, model.dofCount());
  model.pointJacobian(state, link, state.link_poses[static_cast<std::size_t>(link)].translation(), J);
  for (int i = 0; i < model.dofCount(); ++i)
  {
    const double h = 1e-6;
    Eigen::VectorXd qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    model.forwardKinematics(qp, state);
    const Eigen::Vector3d p = state.link_poses[static_cast<std::size_t>(link)].translation();
    model.forwardKinematics(qm, state);
    const Eigen::Vector3d m = state.link_poses[static_cast<std::size_t>(link)].translation();
    EXPECT_LT(((p - m) / (2 * h) - J.col(i)).norm(), 1e-6) << "DOF " << model.dofs()[static_cast<std::size_t>(i)].name;
  }
}
}  // namespace

TEST(PlanarBaseTest, AddsThreeWalkingDofsBetweenOdomAndTheFloatingRoot)
{
  const std::string urdf = readFile(kH1Urdf);
  const sca::KinematicModel fixed = sca::KinematicModel::fromUrdfString(urdf);
  const sca::KinematicModel model = sca::KinematicModel::fromUrdfString(urdf, planarBase(1.05));
  ASSERT_EQ(model.dofCount(), fixed.dofCount() + 3);
  EXPECT_EQ(model.linkName(model.rootLink()), "odom");
  EXPECT_EQ(model.linkName(model.urdfRootLink()), "pelvis");
  ASSERT_TRUE(model.planarBase());
  const int x = model.dofIndex("walk_x"), y = model.dofIndex("walk_y"), yaw = model.dofIndex("walk_yaw");
  ASSERT_GE(x, 0);
  ASSERT_GE(y, 0);
  ASSERT_GE(yaw, 0);
  EXPECT_EQ(model.dofs()[static_cast<std::size_t>(x)].type, sca::JointType::Prismatic);
  EXPECT_EQ(model.dofs()[static_cast<std::size_t>(yaw)].type, sca::JointType::Revolute);
  EXPECT_DOUBLE_EQ(model.dofs()[static_cast<std::size_t>(x)].max_velocity, sca::PlanarBase().max_speed);

  // The base moves the pelvis in the plane and turns it about z, at the standing height; the
  // rest of the tree is the fixed-base model carried along.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dofCount());
  q[x] = 0.4;
  q[y] = -0.2;
  q[yaw] = 0.7;
  sca::KinematicState state = model.makeState();
  model.forwardKinematics(q, state);
  const Eigen::Isometry3d pelvis = state.link_poses[static_cast<std::size_t>(model.urdfRootLink())];
  EXPECT_LT((pelvis.translation() - Eigen::Vector3d(0.4, -0.2, 1.05)).norm(), 1e-12);
  EXPECT_LT((pelvis.linear() - Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix()).norm(), 1e-12);
  sca::KinematicState fixed_state = fixed.makeState();
  Eigen::VectorXd q_fixed = Eigen::VectorXd::Zero(fixed.dofCount());
  for (int i = 0; i < fixed.dofCount(); ++i)
    q_fixed[i] = q[model.dofIndex(fixed.dofs()[static_cast<std::size_t>(i)].name)];
  fixed.forwardKinematics(q_fixed, fixed_state);
  for (int l = 0; l < fixed.linkCount(); ++l)
  {
    const Eigen::Isometry3d expected = pelvis * fixed_state.link_poses[static_cast<std::size_t>(l)];
    const Eigen::Isometry3d got = state.link_poses[static_cast<std::size_t>(model.linkIndex(fixed.linkName(l)))];
    EXPECT_LT((expected.matrix() - got.matrix()).norm(), 1e-12) << fixed.linkName(l);
  }
}

TEST(PlanarBaseTest, JacobiansIncludeTheBaseDofs)
{
  const sca::KinematicModel model = sca::KinematicModel::fromUrdfString(readFile(kH1Urdf), planarBase(1.0));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial)
  {
    Eigen::VectorXd q(model.dofCount());
    for (int i = 0; i < model.dofCount(); ++i)
    {
      const sca::Dof& d = model.dofs()[static_cast<std::size_t>(i)];
      const double lo = std::max(d.lower, -1.0), hi = std::min(d.upper, 1.0);
      q[i] = lo + (hi - lo) * unit(rng);
    }
    expectJacobianMatchesFiniteDifferences(model, model.linkIndex("left_elbow_link"), q);
  }
}

TEST(PlanarBaseTest, RefusesNamesTheUrdfAlreadyHas)
{
  const std::string urdf = readFile(kH1Urdf);
  sca::ModelExtensions ext = planarBase(1.0);
  ext.planar_base->frame = "torso_link";
  EXPECT_THROW(
      {
        try
        {
          sca::KinematicModel::fromUrdfString(urdf, ext);
        }
        catch (const sca::ModelError& e)
        {
          EXPECT_THAT(e.what(), HasSubstr("already has a link 'torso_link'"));
          throw;
        }
      },
      sca::ModelError);
  ext = planarBase(1.0);
  ext.planar_base->yaw = "torso_joint";
  EXPECT_THROW(sca::KinematicModel::fromUrdfString(urdf, ext), sca::ModelError);
}

TEST(PointFrameTest, IsAFixedChildAtThePoint)
{
  sca::ModelExtensions ext = planarBase(1.0);
  ext.point_frames.push_back({"left_arm_point", "left_elbow_link", Eigen::Vector3d(0.17, 0.0, 0.0)});
  const sca::KinematicModel model = sca::KinematicModel::fromUrdfString(readFile(kH1Urdf), ext);
  const int point = model.linkIndex("left_arm_point");
  ASSERT_GE(point, 0);
  EXPECT_EQ(model.parentLink(point), model.linkIndex("left_elbow_link"));
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dofCount());
  q[model.dofIndex("left_elbow_joint")] = 0.8;
  sca::KinematicState state = model.makeState();
  model.forwardKinematics(q, state);
  const Eigen::Isometry3d elbow = state.link_poses[static_cast<std::size_t>(model.linkIndex("left_elbow_link"))];
  EXPECT_LT((state.link_poses[static_cast<std::size_t>(point)].translation() - elbow * Eigen::Vector3d(0.17, 0, 0)).norm(),
            1e-12);
  expectJacobianMatchesFiniteDifferences(model, point, q);
  ext.point_frames.back().parent = "no_such_link";
  EXPECT_THROW(sca::KinematicModel::fromUrdfString(readFile(kH1Urdf), ext), sca::ModelError);
}

TEST(RobotYamlTest, FloatingBaseAndEffectorPointsBuildTheModel)
{
  const YAML::Node root = sca::loadYamlFile(kH1Config);
  const sca::KinematicModel model = sca::modelFromUrdf(readFile(kH1Urdf), root);
  ASSERT_TRUE(model.planarBase());
  EXPECT_GT(model.planarBase()->height, 0.8);  // the H1 pelvis stands about 1 m up
  const sca::RobotConfig config = sca::parseRobotConfig(root, model);
  ASSERT_EQ(config.effectors.size(), 2u);
  for (const sca::Effector& e : config.effectors)
  {
    EXPECT_TRUE(e.has_point) << e.name;
    EXPECT_EQ(model.linkName(e.link_index), e.name + "_point");
    EXPECT_EQ(model.parentLink(e.link_index), model.linkIndex(e.frame));
  }
  // The same YAML on a model built without it: the point frame is missing, and the message says how.
  const sca::KinematicModel bare = sca::KinematicModel::fromUrdfString(readFile(kH1Urdf));
  try
  {
    sca::parseRobotConfig(root, bare);
    ADD_FAILURE() << "expected a ConfigError";
  }
  catch (const sca::ConfigError& e)
  {
    EXPECT_THAT(e.what(), HasSubstr("modelFromUrdf"));
  }
}

TEST(RobotYamlTest, BadFloatingBaseEntriesAreNamed)
{
  const std::string urdf = readFile(kH1Urdf);
  const auto error = [&](const std::string& base) {
    try
    {
      sca::modelFromUrdf(urdf, YAML::Load("floating_base: " + base));
    }
    catch (const std::exception& e)
    {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error("{frame: odom, joints: {x: a, y: b, yaw: c}}"), HasSubstr("floating_base.height: missing"));
  EXPECT_THAT(error("{frame: odom, joints: {x: a, y: a, yaw: c}, height: 1}"), HasSubstr("three different names"));
  EXPECT_THAT(error("{frame: odom, joints: {x: a, y: b, yaw: c}, height: 1, max_speed: -1}"),
              HasSubstr("floating_base.max_speed"));
  EXPECT_THAT(error("{frame: odom, joints: {x: a, y: b, yaw: c}, height: 1, speed: 1}"), HasSubstr("speed"));
  EXPECT_THAT(error("[1, 2]"), HasSubstr("floating_base: must be a map"));
}

TEST(JointNameMapTest, ASubsetLeavesTheOtherDofsAsTheyAre)
{
  const sca::KinematicModel model = sca::KinematicModel::fromUrdfString(readFile(kH1Urdf), planarBase(1.0));
  std::vector<bool> subset(static_cast<std::size_t>(model.dofCount()), false);
  const int elbow = model.dofIndex("left_elbow_joint");
  const int knee = model.dofIndex("left_knee_joint");
  subset[static_cast<std::size_t>(elbow)] = true;
  sca::JointNameMap map(model, subset);
  EXPECT_EQ(map.dofCount(), 1);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(model.dofCount(), 0.25);
  std::string error;
  ASSERT_TRUE(map.read({"left_elbow_joint"}, {0.5}, q, error)) << error;
  EXPECT_DOUBLE_EQ(q[elbow], 0.5);
  EXPECT_DOUBLE_EQ(q[knee], 0.25);
  // A DOF outside the subset is not ours; one inside it must be there.
  ASSERT_TRUE(map.read({"left_knee_joint", "left_elbow_joint"}, {1.0, 0.6}, q, error)) << error;
  EXPECT_DOUBLE_EQ(q[knee], 0.25);
  EXPECT_FALSE(map.read({"left_knee_joint"}, {1.0}, q, error));
  EXPECT_THAT(error, HasSubstr("'left_elbow_joint' is missing"));
}

class MeasuredOnlyDofsTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    root_ = sca::loadYamlFile(kH1Config);
    model_ = std::make_shared<const sca::KinematicModel>(sca::modelFromUrdf(readFile(kH1Urdf), root_));
    robot_ = sca::parseRobotConfig(root_, *model_);
    config_ = sca::parseMotionControlConfig(root_["motion_control"], *model_, "motion_control");
  }

  YAML::Node root_;
  std::shared_ptr<const sca::KinematicModel> model_;
  sca::RobotConfig robot_;
  sca::MotionControlConfig config_;
};

TEST_F(MeasuredOnlyDofsTest, TheLegsAreNotCommandedAndTheArmsAre)
{
  for (const char* leg : {"left_hip_yaw_joint", "left_knee_joint", "right_ankle_joint"})
    EXPECT_FALSE(config_.commanded[static_cast<std::size_t>(model_->dofIndex(leg))]) << leg;
  for (const char* arm : {"walk_x", "torso_joint", "left_elbow_joint", "right_shoulder_pitch_joint"})
    EXPECT_TRUE(config_.commanded[static_cast<std::size_t>(model_->dofIndex(arm))]) << arm;
}

TEST_F(MeasuredOnlyDofsTest, TheHandReachesItsTargetAndTheLegsFollowTheMeasurement)
{
  sca::MotionController controller(model_, robot_, config_);
  Eigen::VectorXd q = robot_.rest_posture;
  const int knee = model_->dofIndex("left_knee_joint");
  q[knee] = 0.3;  // a measured leg posture away from the rest posture
  sca::KinematicState state = model_->makeState();
  model_->forwardKinematics(q, state);
  const int hand = robot_.effectors[0].link_index;
  const Eigen::Vector3d start = state.link_poses[static_cast<std::size_t>(hand)].translation();
  const Eigen::Vector3d target = start + Eigen::Vector3d(0.08, 0.0, 0.06);
  sca::MotionControlInput input;
  input.dt = 1.0 / config_.control_rate;
  input.joint_center = robot_.rest_posture;
  input.effectors.resize(robot_.effectors.size());
  input.effectors[0].has_target = true;
  input.effectors[0].target = target;
  for (int k = 0; k < 4000; ++k)
  {
    input.q = q;
    const sca::MotionControlOutput& out = controller.step(input);
    for (int i = 0; i < model_->dofCount(); ++i)
      if (!config_.commanded[static_cast<std::size_t>(i)])
      {
        ASSERT_EQ(out.qdot_cmd[i], 0.0) << model_->dofs()[static_cast<std::size_t>(i)].name;
        ASSERT_NEAR(out.q_cmd[i], q[i], 1e-12) << model_->dofs()[static_cast<std::size_t>(i)].name;
      }
    q = out.q_cmd;
  }
  EXPECT_DOUBLE_EQ(q[knee], 0.3);
  model_->forwardKinematics(q, state);
  EXPECT_LT((state.link_poses[static_cast<std::size_t>(hand)].translation() - target).norm(), 1e-3);
}

TEST_F(MeasuredOnlyDofsTest, AnEffectorNoCommandedDofMovesIsRefused)
{
  for (int i = 0; i < model_->dofCount(); ++i)
    if (model_->dofMovesLink(i, robot_.effectors[0].link_index))
      config_.commanded[static_cast<std::size_t>(i)] = false;
  EXPECT_THROW(sca::MotionController(model_, robot_, config_), std::invalid_argument);
}

TEST_F(MeasuredOnlyDofsTest, CommandedJointsAreValidated)
{
  const auto error = [&](const std::string& list) {
    YAML::Node section = YAML::Clone(root_["motion_control"]);
    section["commanded_joints"] = YAML::Load(list);
    try
    {
      sca::parseMotionControlConfig(section, *model_, "motion_control");
    }
    catch (const sca::ConfigError& e)
    {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error("[walk_x, walk_y, walk_yaw, nope]"), HasSubstr("commanded_joints[3]: no such joint"));
  EXPECT_THAT(error("[walk_x, walk_y, walk_yaw, walk_x]"), HasSubstr("listed twice"));
  EXPECT_THAT(error("[left_elbow_joint]"), HasSubstr("must list the walking DOF 'walk_x'"));
  EXPECT_THAT(error("[]"), HasSubstr("non-empty list"));
}

TEST(FixedBaseTest, WalkingOffNeedsNoWalkingDofs)
{
  // The H1 with its pelvis fixed to the world (no floating_base): no planar DOFs at all.
  const sca::KinematicModel model = sca::KinematicModel::fromUrdfString(readFile(kH1Urdf));
  YAML::Node root = sca::loadYamlFile(kH1Config);
  root.remove("floating_base");
  YAML::Node motion = root["motion_control"];
  motion["walking"]["enabled"] = false;
  motion["walking"].remove("dofs");
  YAML::Node commanded(YAML::NodeType::Sequence);
  for (const YAML::Node& name : motion["commanded_joints"])
    if (model.dofIndex(name.as<std::string>()) >= 0)
      commanded.push_back(name);
  motion["commanded_joints"] = commanded;
  for (const char* walk : {"walk_x", "walk_y", "walk_yaw"})
  {
    motion["ik_weights"].remove(walk);
    motion["joint_center_weights"].remove(walk);
    root["rest_posture"].remove(walk);
  }
  const auto shared = std::make_shared<const sca::KinematicModel>(
      sca::modelFromUrdf(readFile(kH1Urdf), root));
  const sca::RobotConfig robot = sca::parseRobotConfig(root, *shared);
  const sca::MotionControlConfig config = sca::parseMotionControlConfig(motion, *shared, "motion_control");
  EXPECT_LT(config.walking.x_dof, 0);
  sca::MotionController controller(shared, robot, config);
  sca::MotionControlInput input;
  input.dt = 1.0 / config.control_rate;
  input.q = robot.rest_posture;
  input.joint_center = robot.rest_posture;
  input.effectors.resize(robot.effectors.size());
  input.effectors[0].has_target = true;
  input.effectors[0].target = Eigen::Vector3d(3.0, 0.0, 0.0);  // far out of reach: no walking
  const sca::MotionControlOutput& out = controller.step(input);
  EXPECT_FALSE(out.walking);
  EXPECT_EQ(out.walk_velocity, Eigen::Vector3d::Zero());
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

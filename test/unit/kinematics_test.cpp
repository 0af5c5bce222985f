// The kinematics core against two independent oracles: orocos KDL (kdl_parser on the same URDF)
// and central finite differences of our own forward kinematics; plus the tree structure, the
// per-cycle calls being allocation-free, and every refusal of the URDF loader.
#include "allocation_counter.h"
#include <self_collision_avoidance/kinematics.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <console_bridge/console.h>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treejnttojacsolver.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <queue>
#include <random>
#include <set>
#include <sstream>
#include <string>

using self_collision_avoidance::JointType;
using self_collision_avoidance::KinematicModel;
using self_collision_avoidance::KinematicState;
using self_collision_avoidance::ModelError;
using ::testing::HasSubstr;


namespace
{
const std::string kSourceDir = SCA_SOURCE_DIR;
const std::string kTestRobot = kSourceDir + "/test/data/test_robot.urdf";
const std::string kHumanoid = kSourceDir + "/urdf/humanoid.urdf";
const std::string kBadUrdfDir = kSourceDir + "/test/data/bad_urdf/";

constexpr int kRandomConfigurations = 1000;
constexpr double kKdlTolerance = 1e-9;
constexpr double kFiniteDifferenceStep = 1e-6;
constexpr double kFiniteDifferenceTolerance = 1e-6;  // relative to max(1, |J|)

std::string readFile(const std::string& path)
{
  std::ifstream file(path);
  std::stringstream content;
  content << file.rdbuf();
  return content.str();
}

// A joint vector uniformly inside the limits; continuous joints over one full turn each way.
Eigen::VectorXd randomConfiguration(const KinematicModel& model, std::mt19937& rng)
{
  Eigen::VectorXd q(model.dofCount());
  for (int i = 0; i < model.dofCount(); ++i)
  {
    const auto& dof = model.dofs()[i];
    const double lower = std::isfinite(dof.lower) ? dof.lower : -2.0 * M_PI;
    const double upper = std::isfinite(dof.upper) ? dof.upper : 2.0 * M_PI;
    q[i] = std::uniform_real_distribution<double>(lower, upper)(rng);
  }
  return q;
}

Eigen::Vector3d randomPoint(std::mt19937& rng, double half_width)
{
  std::uniform_real_distribution<double> u(-half_width, half_width);
  return Eigen::Vector3d(u(rng), u(rng), u(rng));
}

// KDL knows no mimic joints: kdl_parser turns a mimic joint into a joint of its own. The
// oracle therefore runs KDL on the expanded joint vector (each KDL joint at multiplier * q[dof] +
// offset) and folds the KDL Jacobian columns back onto our DOFs (chain rule).
class KdlOracle
{
public:
  explicit KdlOracle(const std::string& urdf_xml, const KinematicModel& model) : model_(model)
  {
    if (!kdl_parser::treeFromString(urdf_xml, tree_))
      throw std::runtime_error("kdl_parser failed");
    for (const auto& entry : tree_.getSegments())
    {
      const KDL::Segment& segment = GetTreeElementSegment(entry.second);
      if (segment.getJoint().getType() == KDL::Joint::None)
        continue;
      const int q_nr = static_cast<int>(GetTreeElementQNr(entry.second));
      const std::string& joint_name = segment.getJoint().getName();
      bool found = false;
      for (const auto& joint : model.joints())
      {
        if (joint.name == joint_name)
        {
          kdl_joints_.push_back({q_nr, joint.dof, joint.multiplier, joint.offset});
          found = true;
        }
      }
      if (!found)
        throw std::runtime_error("KDL joint " + joint_name + " unknown to our model");
    }
    fk_ = std::make_unique<KDL::TreeFkSolverPos_recursive>(tree_);
    jac_ = std::make_unique<KDL::TreeJntToJacSolver>(tree_);
  }

  unsigned int jointCount() const { return tree_.getNrOfJoints(); }

  KDL::JntArray expand(const Eigen::VectorXd& q) const
  {
    KDL::JntArray q_kdl(tree_.getNrOfJoints());
    for (const auto& joint : kdl_joints_)
      q_kdl(joint.q_nr) = joint.multiplier * q[joint.dof] + joint.offset;
    return q_kdl;
  }

  Eigen::Isometry3d pose(const KDL::JntArray& q_kdl, const std::string& link) const
  {
    KDL::Frame frame;
    if (fk_->JntToCart(q_kdl, frame, link) < 0)
      throw std::runtime_error("KDL FK failed for " + link);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
        pose.linear()(r, c) = frame.M(r, c);
      pose.translation()[r] = frame.p[r];
    }
    return pose;
  }

  // 6 x dofCount Jacobian of `point` (root frame) fixed on `link`, from KDL.
  Eigen::MatrixXd spatialJacobian(const KDL::JntArray& q_kdl, const std::string& link,
                                  const Eigen::Vector3d& point) const
  {
    KDL::Jacobian jacobian(tree_.getNrOfJoints());
    if (jac_->JntToJac(q_kdl, jacobian, link) < 0)
      throw std::runtime_error("KDL Jacobian failed for " + link);
    // KDL's reference point is the link origin; move it to the point.
    const Eigen::Vector3d origin = pose(q_kdl, link).translation();
    jacobian.changeRefPoint(KDL::Vector(point.x() - origin.x(), point.y() - origin.y(), point.z() - origin.z()));
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, model_.dofCount());
    for (const auto& joint : kdl_joints_)
      for (int r = 0; r < 6; ++r)
        J(r, joint.dof) += joint.multiplier * jacobian(r, joint.q_nr);
    return J;
  }

private:
  struct KdlJoint
  {
    int q_nr;
    int dof;
    double multiplier;
    double offset;
  };
  const KinematicModel& model_;
  KDL::Tree tree_;
  std::vector<KdlJoint> kdl_joints_;
  std::unique_ptr<KDL::TreeFkSolverPos_recursive> fk_;
  std::unique_ptr<KDL::TreeJntToJacSolver> jac_;
};

void expectAgreesWithKdl(const std::string& path)
{
  const std::string xml = readFile(path);
  ASSERT_FALSE(xml.empty()) << "cannot read " << path;
  const KinematicModel model = KinematicModel::fromUrdfString(xml);
  const KdlOracle kdl(xml, model);
  // Every movable joint (DOF or mimic) is a KDL joint.
  int movable = 0;
  for (const auto& joint : model.joints())
    movable += joint.type != JointType::Fixed;
  ASSERT_EQ(static_cast<int>(kdl.jointCount()), movable);

  KinematicState state = model.makeState();
  Eigen::MatrixXd Jp(3, model.dofCount());
  Eigen::MatrixXd Js(6, model.dofCount());
  std::mt19937 rng(20061204);
  double worst_fk = 0.0;
  double worst_jacobian = 0.0;
  for (int sample = 0; sample < kRandomConfigurations; ++sample)
  {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    model.forwardKinematics(q, state);
    const KDL::JntArray q_kdl = kdl.expand(q);
    for (int link = 1; link < model.linkCount(); ++link)
    {
      const std::string& name = model.linkName(link);
      const Eigen::Isometry3d expected = kdl.pose(q_kdl, name);
      const double fk_error = std::max((state.link_poses[link].translation() - expected.translation()).norm(),
                                       (state.link_poses[link].linear() - expected.linear()).cwiseAbs().maxCoeff());
      worst_fk = std::max(worst_fk, fk_error);
      ASSERT_LT(fk_error, kKdlTolerance) << "link " << name << " sample " << sample;

      // A point near the link, fixed on it.
      const Eigen::Vector3d point = state.link_poses[link] * randomPoint(rng, 0.3);
      const Eigen::MatrixXd expected_J = kdl.spatialJacobian(q_kdl, name, point);
      model.pointJacobian(state, link, point, Jp);
      model.spatialJacobian(state, link, point, Js);
      const double jacobian_error = std::max((Jp - expected_J.topRows(3)).cwiseAbs().maxCoeff(),
                                             (Js - expected_J).cwiseAbs().maxCoeff());
      worst_jacobian = std::max(worst_jacobian, jacobian_error);
      ASSERT_LT(jacobian_error, kKdlTolerance) << "link " << name << " sample " << sample << "\nours\n"
                                               << Js << "\nKDL\n"
                                               << expected_J;
    }
  }
  testing::Test::RecordProperty("worst_fk_error", std::to_string(worst_fk));
  testing::Test::RecordProperty("worst_jacobian_error", std::to_string(worst_jacobian));
}

// Angular velocity w with R(q + h) R(q - h)^T = exp(2 h [w]x), to first order.
Eigen::Vector3d rotationDifference(const Eigen::Matrix3d& plus, const Eigen::Matrix3d& minus)
{
  const Eigen::AngleAxisd delta(plus * minus.transpose());
  return delta.angle() * delta.axis();
}

void expectJacobiansMatchFiniteDifferences(const std::string& path)
{
  const KinematicModel model = KinematicModel::fromUrdfFile(path);
  KinematicState state = model.makeState();
  KinematicState plus = model.makeState();
  KinematicState minus = model.makeState();
  Eigen::MatrixXd Jp(3, model.dofCount());
  Eigen::MatrixXd Js(6, model.dofCount());
  std::mt19937 rng(1983);
  // Finite differences cost 2 * dofCount forward kinematics per configuration: fewer samples
  // than against KDL, still every link and every DOF each time.
  const int samples = kRandomConfigurations / 4;
  for (int sample = 0; sample < samples; ++sample)
  {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    model.forwardKinematics(q, state);
    std::vector<Eigen::Vector3d> local_points(model.linkCount());
    for (auto& point : local_points)
      point = randomPoint(rng, 0.3);
    // fd[link] = 6 x dofCount numerical Jacobian of the link's point.
    std::vector<Eigen::MatrixXd> fd(model.linkCount(), Eigen::MatrixXd::Zero(6, model.dofCount()));
    for (int dof = 0; dof < model.dofCount(); ++dof)
    {
      Eigen::VectorXd q_plus = q;
      Eigen::VectorXd q_minus = q;
      q_plus[dof] += kFiniteDifferenceStep;
      q_minus[dof] -= kFiniteDifferenceStep;
      model.forwardKinematics(q_plus, plus);
      model.forwardKinematics(q_minus, minus);
      for (int link = 0; link < model.linkCount(); ++link)
      {
        fd[link].block<3, 1>(0, dof) = (plus.link_poses[link] * local_points[link] -
                                        minus.link_poses[link] * local_points[link]) /
                                       (2.0 * kFiniteDifferenceStep);
        fd[link].block<3, 1>(3, dof) =
            rotationDifference(plus.link_poses[link].linear(), minus.link_poses[link].linear()) /
            (2.0 * kFiniteDifferenceStep);
      }
    }
    for (int link = 0; link < model.linkCount(); ++link)
    {
      const Eigen::Vector3d point = state.link_poses[link] * local_points[link];
      model.pointJacobian(state, link, point, Jp);
      model.spatialJacobian(state, link, point, Js);
      const double scale = std::max(1.0, fd[link].cwiseAbs().maxCoeff());
      ASSERT_LT((Jp - fd[link].topRows(3)).cwiseAbs().maxCoeff(), kFiniteDifferenceTolerance * scale)
          << "point Jacobian, link " << model.linkName(link) << " sample " << sample << "\nours\n"
          << Jp << "\nfinite differences\n"
          << fd[link].topRows(3);
      ASSERT_LT((Js - fd[link]).cwiseAbs().maxCoeff(), kFiniteDifferenceTolerance * scale)
          << "spatial Jacobian, link " << model.linkName(link) << " sample " << sample << "\nours\n"
          << Js << "\nfinite differences\n"
          << fd[link];
    }
  }
}

std::string refusalOf(const std::string& file)
{
  try
  {
    KinematicModel::fromUrdfFile(kBadUrdfDir + file);
  }
  catch (const ModelError& e)
  {
    return e.what();
  }
  ADD_FAILURE() << file << " was accepted";
  return "";
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// Against KDL and finite differences

TEST(KinematicsAgainstKdl, TestRobotFkAndJacobians) { expectAgreesWithKdl(kTestRobot); }

TEST(KinematicsAgainstKdl, HumanoidFkAndJacobians) { expectAgreesWithKdl(kHumanoid); }

TEST(KinematicsFiniteDifferences, TestRobotJacobians) { expectJacobiansMatchFiniteDifferences(kTestRobot); }

TEST(KinematicsFiniteDifferences, HumanoidJacobians) { expectJacobiansMatchFiniteDifferences(kHumanoid); }

// ---------------------------------------------------------------------------------------------
// Structure of the tree

TEST(KinematicModelStructure, RootFirstParentsBeforeChildren)
{
  for (const std::string& path : {kTestRobot, kHumanoid})
  {
    SCOPED_TRACE(path);
    const KinematicModel model = KinematicModel::fromUrdfFile(path);
    ASSERT_GT(model.linkCount(), 1);
    EXPECT_EQ(model.rootLink(), 0);
    EXPECT_EQ(model.parentLink(0), -1);
    EXPECT_EQ(model.parentJoint(0), -1);
    // Every link but the root is the child of exactly one joint.
    EXPECT_EQ(static_cast<int>(model.joints().size()), model.linkCount() - 1);
    for (int link = 1; link < model.linkCount(); ++link)
    {
      EXPECT_GE(model.parentLink(link), 0);
      EXPECT_LT(model.parentLink(link), link) << model.linkName(link);
      const auto& joint = model.joints()[model.parentJoint(link)];
      EXPECT_EQ(joint.child_link, link);
      EXPECT_EQ(joint.parent_link, model.parentLink(link));
      EXPECT_EQ(model.linkIndex(model.linkName(link)), link);
    }
    for (std::size_t j = 0; j < model.joints().size(); ++j)
    {
      const auto& joint = model.joints()[j];
      // The joint that leads to a joint's parent link comes earlier.
      const int before = model.parentJoint(joint.parent_link);
      EXPECT_LT(before, static_cast<int>(j)) << joint.name;
      EXPECT_NEAR(joint.axis.norm(), 1.0, 1e-12) << joint.name;
    }
    EXPECT_EQ(model.linkIndex("no_such_link"), -1);
    EXPECT_EQ(model.dofIndex("no_such_joint"), -1);
  }
}

TEST(KinematicModelStructure, TestRobotDofsLimitsAndMimics)
{
  const KinematicModel model = KinematicModel::fromUrdfFile(kTestRobot);
  // Movable non-mimic joints of test_robot.urdf: lift turn shoulder elbow wrist finger_left neck
  // spinner slide.
  EXPECT_EQ(model.dofCount(), 9);
  for (const char* mimic : {"finger_right", "finger_tip_joint", "head_tilt"})
    EXPECT_EQ(model.dofIndex(mimic), -1) << mimic;
  for (const char* fixed : {"mount", "tool_joint"})
    EXPECT_EQ(model.dofIndex(fixed), -1) << fixed;

  const int elbow = model.dofIndex("elbow");
  ASSERT_GE(elbow, 0);
  EXPECT_EQ(model.dofs()[elbow].type, JointType::Continuous);
  EXPECT_TRUE(std::isinf(model.lowerLimits()[elbow]) && model.lowerLimits()[elbow] < 0);
  EXPECT_TRUE(std::isinf(model.upperLimits()[elbow]) && model.upperLimits()[elbow] > 0);
  EXPECT_DOUBLE_EQ(model.velocityLimits()[elbow], 3.0);
  // Continuous without <limit>: no velocity limit.
  const int spinner = model.dofIndex("spinner");
  ASSERT_GE(spinner, 0);
  EXPECT_TRUE(std::isinf(model.velocityLimits()[spinner]));
  const int lift = model.dofIndex("lift");
  ASSERT_GE(lift, 0);
  EXPECT_EQ(model.dofs()[lift].type, JointType::Prismatic);
  EXPECT_DOUBLE_EQ(model.lowerLimits()[lift], 0.0);
  EXPECT_DOUBLE_EQ(model.upperLimits()[lift], 0.5);
  EXPECT_DOUBLE_EQ(model.velocityLimits()[lift], 0.2);

  // Mimic chains resolve to the driving DOF with composed multiplier/offset:
  // finger_tip_joint = 2 * finger_right + 0.1 = 2 * (-1 * finger_left) + 0.1.
  const int finger = model.dofIndex("finger_left");
  for (const auto& joint : model.joints())
  {
    if (joint.name == "finger_right")
    {
      EXPECT_EQ(joint.dof, finger);
      EXPECT_DOUBLE_EQ(joint.multiplier, -1.0);
      EXPECT_DOUBLE_EQ(joint.offset, 0.0);
    }
    if (joint.name == "finger_tip_joint")
    {
      EXPECT_EQ(joint.dof, finger);
      EXPECT_DOUBLE_EQ(joint.multiplier, -2.0);
      EXPECT_DOUBLE_EQ(joint.offset, 0.1);
    }
    if (joint.name == "head_tilt")
    {
      EXPECT_EQ(joint.dof, model.dofIndex("neck"));
      EXPECT_DOUBLE_EQ(joint.multiplier, 0.5);
      EXPECT_DOUBLE_EQ(joint.offset, 0.2);
    }
  }
}

TEST(KinematicModelStructure, MimicJointFollowsItsDof)
{
  // The pose of the mimic joint's child relative to its parent is the joint's own motion at
  // multiplier * q + offset: check finger_tip (revolute about x at -2 * finger_left + 0.1).
  const KinematicModel model = KinematicModel::fromUrdfFile(kTestRobot);
  KinematicState state = model.makeState();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dofCount());
  const int finger = model.dofIndex("finger_left");
  for (double position : {0.0, 0.01, 0.035})
  {
    q[finger] = position;
    model.forwardKinematics(q, state);
    const Eigen::Isometry3d relative = state.link_poses[model.linkIndex("finger_r")].inverse() *
                                       state.link_poses[model.linkIndex("finger_tip")];
    const Eigen::AngleAxisd rotation(relative.linear());
    EXPECT_NEAR(rotation.angle(), std::abs(-2.0 * position + 0.1), 1e-12);
    EXPECT_NEAR(std::abs(rotation.axis().x()), 1.0, 1e-9);
    // finger_r slides along y of hand by -finger_left (mimic multiplier -1).
    const Eigen::Isometry3d finger_r = state.link_poses[model.linkIndex("hand")].inverse() *
                                       state.link_poses[model.linkIndex("finger_r")];
    EXPECT_NEAR(finger_r.translation().y(), -0.02 - position, 1e-12);
  }
}

TEST(KinematicModelStructure, DofMovesLinkExactlyWhenTheLinkMoves)
{
  // Independent definition: a DOF moves a link when changing it changes the link's pose.
  for (const std::string& path : {kTestRobot, kHumanoid})
  {
    SCOPED_TRACE(path);
    const KinematicModel model = KinematicModel::fromUrdfFile(path);
    KinematicState base = model.makeState();
    KinematicState moved = model.makeState();
    std::mt19937 rng(7);
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    model.forwardKinematics(q, base);
    for (int dof = 0; dof < model.dofCount(); ++dof)
    {
      Eigen::VectorXd q_moved = q;
      q_moved[dof] += 0.05;
      model.forwardKinematics(q_moved, moved);
      for (int link = 0; link < model.linkCount(); ++link)
      {
        const bool pose_changed = !moved.link_poses[link].isApprox(base.link_poses[link], 1e-12);
        EXPECT_EQ(model.dofMovesLink(dof, link), pose_changed)
            << "dof " << model.dofs()[dof].name << " link " << model.linkName(link);
      }
    }
  }
}

TEST(KinematicModelStructure, LinksBetweenIsTheTreePath)
{
  // Independent definition: breadth-first search over the undirected tree.
  for (const std::string& path : {kTestRobot, kHumanoid})
  {
    SCOPED_TRACE(path);
    const KinematicModel model = KinematicModel::fromUrdfFile(path);
    const int n = model.linkCount();
    std::vector<std::vector<int>> neighbours(n);
    for (int link = 1; link < n; ++link)
    {
      neighbours[link].push_back(model.parentLink(link));
      neighbours[model.parentLink(link)].push_back(link);
    }
    for (int a = 0; a < n; ++a)
    {
      std::vector<int> previous(n, -2);
      std::queue<int> open;
      open.push(a);
      previous[a] = -1;
      while (!open.empty())
      {
        const int link = open.front();
        open.pop();
        for (int next : neighbours[link])
          if (previous[next] == -2)
          {
            previous[next] = link;
            open.push(next);
          }
      }
      for (int b = 0; b < n; ++b)
      {
        std::vector<int> expected;  // from a to b, ends excluded
        for (int link = previous[b]; link != a && link >= 0; link = previous[link])
          expected.insert(expected.begin(), link);
        if (a == b)
          expected.clear();
        EXPECT_EQ(model.linksBetween(a, b), expected) << model.linkName(a) << " -> " << model.linkName(b);
      }
    }
  }
}

TEST(KinematicModelStructure, MakeStateIsInsideTheLimitsAndConsistent)
{
  const KinematicModel model = KinematicModel::fromUrdfFile(kTestRobot);
  KinematicState state = model.makeState();
  ASSERT_EQ(state.q.size(), model.dofCount());
  ASSERT_EQ(static_cast<int>(state.link_poses.size()), model.linkCount());
  ASSERT_EQ(state.joint_axes.size(), model.joints().size());
  ASSERT_EQ(state.joint_positions.size(), model.joints().size());
  for (int i = 0; i < model.dofCount(); ++i)
  {
    EXPECT_GE(state.q[i], model.dofs()[i].lower);
    EXPECT_LE(state.q[i], model.dofs()[i].upper);
    // Zero clamped into the limits.
    EXPECT_DOUBLE_EQ(state.q[i], std::min(std::max(0.0, model.dofs()[i].lower), model.dofs()[i].upper));
  }
  KinematicState recomputed = model.makeState();
  model.forwardKinematics(state.q, recomputed);
  for (int link = 0; link < model.linkCount(); ++link)
    EXPECT_TRUE(recomputed.link_poses[link].isApprox(state.link_poses[link], 1e-15)) << model.linkName(link);
}

TEST(KinematicModelStructure, RootJacobianIsZero)
{
  const KinematicModel model = KinematicModel::fromUrdfFile(kTestRobot);
  KinematicState state = model.makeState();
  Eigen::MatrixXd J = Eigen::MatrixXd::Ones(6, model.dofCount());
  model.spatialJacobian(state, model.rootLink(), Eigen::Vector3d(1, 2, 3), J);
  EXPECT_EQ(J.cwiseAbs().maxCoeff(), 0.0);
}

TEST(KinematicModelStructure, WrongSizesAreRefused)
{
  const KinematicModel model = KinematicModel::fromUrdfFile(kTestRobot);
  KinematicState state = model.makeState();
  EXPECT_THROW(model.forwardKinematics(Eigen::VectorXd::Zero(model.dofCount() + 1), state), std::invalid_argument);
  Eigen::MatrixXd wrong(3, model.dofCount() + 1);
  EXPECT_THROW(model.pointJacobian(state, 1, Eigen::Vector3d::Zero(), wrong), std::invalid_argument);
  Eigen::MatrixXd three(3, model.dofCount());
  EXPECT_THROW(model.spatialJacobian(state, 1, Eigen::Vector3d::Zero(), three), std::invalid_argument);
  EXPECT_THROW(model.pointJacobian(state, model.linkCount(), Eigen::Vector3d::Zero(), three), std::out_of_range);
}

TEST(KinematicModelStructure, PerCycleCallsDoNotAllocate)
{
#if !SCA_COUNT_ALLOCATIONS
  GTEST_SKIP() << "allocation counting is off under the address sanitizer";
#else
  const KinematicModel model = KinematicModel::fromUrdfFile(kTestRobot);
  KinematicState state = model.makeState();
  Eigen::MatrixXd Jp(3, model.dofCount());
  Eigen::MatrixXd Js(6, model.dofCount());
  std::mt19937 rng(3);
  const Eigen::VectorXd q = randomConfiguration(model, rng);
  const Eigen::Vector3d point(0.1, 0.2, 0.3);
  const int hand = model.linkIndex("finger_tip");
  Eigen::MatrixXd stacked(6, model.dofCount());
  // The counter itself works: a vector allocates.
  sca_test::startCountingAllocations();
  std::vector<double>* probe = new std::vector<double>(100);
  sca_test::stopCountingAllocations();
  delete probe;
  ASSERT_GT(sca_test::g_allocations.load(), 0);

  sca_test::startCountingAllocations();
  for (int i = 0; i < 10; ++i)
  {
    model.forwardKinematics(q, state);
    model.pointJacobian(state, hand, point, Jp);
    model.spatialJacobian(state, hand, point, Js);
    // A block of a bigger matrix, as a stacked effector Jacobian is filled.
    model.pointJacobian(state, hand, point, stacked.bottomRows(3));
  }
  sca_test::stopCountingAllocations();
  EXPECT_EQ(sca_test::g_allocations.load(), 0);
#endif
}

// ---------------------------------------------------------------------------------------------
// Refusals of the URDF loader: one test each, the message names the offending element.

TEST(UrdfLoader, RestoresTheConsoleBridgeHandler)
{
  // The loader captures urdfdom's console_bridge errors for its message; afterwards whoever
  // handled console_bridge output before (rosconsole in a nodelet) must handle it again.
  // console_bridge keeps (and may hand back) pointers to handlers: a static one, and the
  // original handler reinstalled at the end.
  static console_bridge::OutputHandlerSTD handler;
  console_bridge::OutputHandler* const original = console_bridge::getOutputHandler();
  console_bridge::useOutputHandler(&handler);
  EXPECT_THROW(KinematicModel::fromUrdfFile(kBadUrdfDir + "two_roots.urdf"), ModelError);
  EXPECT_EQ(console_bridge::getOutputHandler(), &handler);
  EXPECT_NO_THROW(KinematicModel::fromUrdfFile(kTestRobot));
  EXPECT_EQ(console_bridge::getOutputHandler(), &handler);
  console_bridge::useOutputHandler(original);
}

TEST(UrdfRefusal, MissingFile)
{
  try
  {
    KinematicModel::fromUrdfFile(kBadUrdfDir + "no_such_file.urdf");
    FAIL() << "accepted a missing file";
  }
  catch (const ModelError& e)
  {
    EXPECT_THAT(e.what(), HasSubstr("no_such_file.urdf"));
  }
}

TEST(UrdfRefusal, MalformedXml)
{
  const std::string message = refusalOf("malformed_xml.urdf");
  EXPECT_THAT(message, HasSubstr("malformed_xml.urdf"));
  EXPECT_THAT(message, HasSubstr("cannot parse the URDF"));
}

TEST(UrdfRefusal, EmptyString)
{
  EXPECT_THROW(KinematicModel::fromUrdfString(""), ModelError);
}

TEST(UrdfRefusal, UnknownChildLink)
{
  const std::string message = refusalOf("unknown_child_link.urdf");
  EXPECT_THAT(message, HasSubstr("j_ghost"));
  EXPECT_THAT(message, HasSubstr("ghost_link"));
}

TEST(UrdfRefusal, NoRootBecauseOfALoop)
{
  const std::string message = refusalOf("no_root_loop.urdf");
  EXPECT_THAT(message, HasSubstr("root"));
  EXPECT_THAT(message, HasSubstr("loop"));
}

TEST(UrdfRefusal, TwoRoots)
{
  const std::string message = refusalOf("two_roots.urdf");
  EXPECT_THAT(message, HasSubstr("root_one"));
  EXPECT_THAT(message, HasSubstr("root_two"));
}

TEST(UrdfRefusal, LoopThroughALinkWithTwoParents)
{
  const std::string message = refusalOf("loop_two_parents.urdf");
  EXPECT_THAT(message, HasSubstr("'elbow_link'"));
  EXPECT_THAT(message, HasSubstr("'upper_to_elbow'"));
  EXPECT_THAT(message, HasSubstr("'forearm_to_elbow'"));
  EXPECT_THAT(message, HasSubstr("loop"));
}

TEST(UrdfRefusal, LoopDetachedFromTheRoot)
{
  const std::string message = refusalOf("detached_loop.urdf");
  EXPECT_THAT(message, HasSubstr("'ring_a'"));
  EXPECT_THAT(message, HasSubstr("'ring_b'"));
  EXPECT_THAT(message, HasSubstr("loop"));
}

TEST(UrdfRefusal, FloatingJoint)
{
  const std::string message = refusalOf("floating_joint.urdf");
  EXPECT_THAT(message, HasSubstr("'free_flyer'"));
  EXPECT_THAT(message, HasSubstr("floating"));
}

TEST(UrdfRefusal, PlanarJoint)
{
  const std::string message = refusalOf("planar_joint.urdf");
  EXPECT_THAT(message, HasSubstr("'floor_plane'"));
  EXPECT_THAT(message, HasSubstr("planar"));
}

TEST(UrdfRefusal, UnknownJointType)
{
  const std::string message = refusalOf("unknown_joint_type.urdf");
  EXPECT_THAT(message, HasSubstr("twister"));
  EXPECT_THAT(message, HasSubstr("helical"));
}

TEST(UrdfRefusal, MimicOfAnUnknownJoint)
{
  const std::string message = refusalOf("mimic_unknown.urdf");
  EXPECT_THAT(message, HasSubstr("'follower'"));
  EXPECT_THAT(message, HasSubstr("'no_such_leader'"));
}

TEST(UrdfRefusal, MimicCycle)
{
  const std::string message = refusalOf("mimic_cycle.urdf");
  EXPECT_THAT(message, HasSubstr("'ping'"));
  EXPECT_THAT(message, HasSubstr("'pong'"));
  EXPECT_THAT(message, HasSubstr("cycle"));
}

TEST(UrdfRefusal, MimicOfAFixedJoint)
{
  const std::string message = refusalOf("mimic_fixed.urdf");
  EXPECT_THAT(message, HasSubstr("'follower'"));
  EXPECT_THAT(message, HasSubstr("'rigid'"));
  EXPECT_THAT(message, HasSubstr("fixed"));
}

TEST(UrdfRefusal, RevoluteWithoutLimit)
{
  EXPECT_THAT(refusalOf("revolute_without_limit.urdf"), HasSubstr("unlimited_elbow"));
}

TEST(UrdfRefusal, PrismaticWithoutLimit)
{
  EXPECT_THAT(refusalOf("prismatic_without_limit.urdf"), HasSubstr("unlimited_slider"));
}

TEST(UrdfRefusal, LimitsReversed)
{
  const std::string message = refusalOf("limits_reversed.urdf");
  EXPECT_THAT(message, HasSubstr("'backwards_knee'"));
  EXPECT_THAT(message, HasSubstr("lower < upper"));
}

TEST(UrdfRefusal, LimitsWithoutRange)
{
  // urdfdom defaults a missing lower/upper to 0: an empty range, refused.
  const std::string message = refusalOf("limits_missing_range.urdf");
  EXPECT_THAT(message, HasSubstr("'frozen_hip'"));
  EXPECT_THAT(message, HasSubstr("lower < upper"));
}

TEST(UrdfRefusal, ZeroVelocityLimit)
{
  const std::string message = refusalOf("zero_velocity_limit.urdf");
  EXPECT_THAT(message, HasSubstr("'stuck_wrist'"));
  EXPECT_THAT(message, HasSubstr("velocity"));
}

TEST(UrdfRefusal, MissingVelocityLimit)
{
  const std::string message = refusalOf("missing_velocity_limit.urdf");
  EXPECT_THAT(message, HasSubstr("lazy_ankle"));
  EXPECT_THAT(message, HasSubstr("velocity"));
}

TEST(UrdfRefusal, ZeroAxis)
{
  const std::string message = refusalOf("zero_axis.urdf");
  EXPECT_THAT(message, HasSubstr("'pointless_joint'"));
  EXPECT_THAT(message, HasSubstr("axis"));
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

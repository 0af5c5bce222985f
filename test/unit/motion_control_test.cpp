// Whole-body motion control (paper Section III.A eqs. 1-4, Section IV) on the humanoid:
// pseudo-inverse and projector against their closed forms, exact nullspace motion, reaching,
// limits under random and non-finite inputs, emergency stop, task intervals, walking (Fig. 7),
// and no heap allocation per cycle.
#include "allocation_counter.h"
#include <self_collision_avoidance/motion_control.h>
#include <self_collision_avoidance/experiment/target_run.h>

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>


namespace self_collision_avoidance
{
namespace
{
const std::string kUrdf = std::string(SCA_SOURCE_DIR) + "/urdf/humanoid.urdf";
const std::string kYaml = std::string(SCA_SOURCE_DIR) + "/config/humanoid.yaml";
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Humanoid
{
  std::shared_ptr<const KinematicModel> model;
  RobotConfig robot;
  YAML::Node yaml;
  MotionControlConfig config;
};

// How the experiment judges a target run (config/experiment.yaml, target_run): the settle speed
// and the time limit within which an arm must have settled.
TargetRunConfig experimentJudge()
{
  return parseTargetRunConfig(loadYamlFile(std::string(SCA_SOURCE_DIR) + "/config/experiment.yaml")["target_run"],
                              "target_run");
}

Humanoid loadHumanoid()
{
  Humanoid h;
  h.model = std::make_shared<const KinematicModel>(KinematicModel::fromUrdfFile(kUrdf));
  h.yaml = loadYamlFile(kYaml);
  h.robot = parseRobotConfig(h.yaml, *h.model);
  h.config = parseMotionControlConfig(h.yaml["motion_control"], *h.model, "motion_control");
  return h;
}

class MotionControlTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    h_ = loadHumanoid();
    makeController();
  }

  void makeController()
  {
    controller_ = std::make_unique<MotionController>(h_.model, h_.robot, h_.config);
    input_ = controller_->makeInput();
    state_ = h_.model->makeState();
    left_ = controller_->effectorIndex("left_arm");
    right_ = controller_->effectorIndex("right_arm");
    ASSERT_GE(left_, 0);
    ASSERT_GE(right_, 0);
  }

  int dof(const std::string& name) const
  {
    const int i = h_.model->dofIndex(name);
    EXPECT_GE(i, 0) << name;
    return i;
  }

  Eigen::Vector3d effectorPosition(const Eigen::VectorXd& q, int effector)
  {
    h_.model->forwardKinematics(q, state_);
    return state_.link_poses[static_cast<std::size_t>(controller_->effector(effector).link_index)].translation();
  }

  // One cycle with a perfect plant: the measured q of the next cycle is the command.
  const MotionControlOutput& cycle()
  {
    const MotionControlOutput& out = controller_->step(input_);
    if (out.status == MotionControlStatus::Ok || out.status == MotionControlStatus::EmergencyStop)
      input_.q = out.q_cmd;
    return out;
  }

  void run(double seconds)
  {
    const int steps = static_cast<int>(std::lround(seconds / input_.dt));
    for (int k = 0; k < steps; ++k)
      cycle();
  }

  void setTarget(int effector, const Eigen::Vector3d& target)
  {
    input_.effectors[static_cast<std::size_t>(effector)].has_target = true;
    input_.effectors[static_cast<std::size_t>(effector)].target = target;
  }

  // A wrist position reachable without walking: the rest posture with the arms raised forward.
  Eigen::Vector3d reachablePoint(int effector, double shoulder_pitch, double elbow)
  {
    Eigen::VectorXd q = h_.robot.rest_posture;
    const std::string side = effector == left_ ? "l_" : "r_";
    q[dof(side + "shoulder_pitch")] = shoulder_pitch;
    q[dof(side + "elbow")] = elbow;
    return effectorPosition(q, effector);
  }

  Humanoid h_;
  std::unique_ptr<MotionController> controller_;
  MotionControlInput input_;
  KinematicState state_;
  int left_ = -1;
  int right_ = -1;
};

// ---------------------------------------------------------------------------------------------
TEST(WeightedPseudoInverseTest, MatchesClosedFormAndProjectsExactly)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const int m = 6;
  const int n = 21;
  WeightedPseudoInverse solver(m, n);
  for (int trial = 0; trial < 50; ++trial)
  {
    Eigen::MatrixXd J(m, n);
    for (int r = 0; r < m; ++r)
      for (int c = 0; c < n; ++c)
        J(r, c) = uniform(rng);
    Eigen::VectorXd w(n);
    for (int c = 0; c < n; ++c)
      w[c] = 0.5 + 10.0 * (uniform(rng) + 1.0);
    const Eigen::VectorXd w_inv = w.cwiseInverse();
    const double lambda = 0.05;
    solver.compute(J, w_inv, lambda);

    const Eigen::MatrixXd Wi = w_inv.asDiagonal();
    const Eigen::MatrixXd expected =
        Wi * J.transpose() * (J * Wi * J.transpose() + lambda * lambda * Eigen::MatrixXd::Identity(m, m)).inverse();
    EXPECT_LT((solver.pinv() - expected).cwiseAbs().maxCoeff(), 1e-10);
    const Eigen::MatrixXd& N = solver.nullspace();
    EXPECT_LT((J * N).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT((N * N - N).cwiseAbs().maxCoeff(), 1e-10);
    // The undamped weighted inverse: N = I - J#_0 J.
    const Eigen::MatrixXd pinv0 = Wi * J.transpose() * (J * Wi * J.transpose()).inverse();
    EXPECT_LT((N - (Eigen::MatrixXd::Identity(n, n) - pinv0 * J)).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_EQ(solver.rank(), m);
  }
}

TEST(WeightedPseudoInverseTest, RankDeficientJacobianStillProjectsExactly)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const int m = 6;
  const int n = 21;
  WeightedPseudoInverse solver(m, n);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m, n);
  for (int r = 0; r < 3; ++r)  // second effector without a task: zero rows
    for (int c = 0; c < n; ++c)
      J(r, c) = uniform(rng);
  J.col(4).setZero();  // a locked DOF
  J.row(2) = 0.3 * J.row(0) - 2.0 * J.row(1);  // and a singular first task
  const Eigen::VectorXd w_inv = Eigen::VectorXd::Constant(n, 0.5);
  for (double lambda : {0.0, 0.05})
  {
    solver.compute(J, w_inv, lambda);
    EXPECT_EQ(solver.rank(), 2);
    EXPECT_LT((J * solver.nullspace()).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_TRUE(solver.pinv().allFinite());
    EXPECT_LT(solver.pinv().row(4).cwiseAbs().maxCoeff(), 1e-15);  // a locked DOF never moves
  }
}

// ---------------------------------------------------------------------------------------------
TEST_F(MotionControlTest, JacobianIsTheEffectorPositionDerivativeAndJNIsZero)
{
  std::mt19937 rng(3);
  const Eigen::VectorXd lo = h_.model->lowerLimits().cwiseMax(-3.0);
  const Eigen::VectorXd hi = h_.model->upperLimits().cwiseMin(3.0);
  for (int trial = 0; trial < 20; ++trial)
  {
    Eigen::VectorXd q(lo.size());
    for (int i = 0; i < q.size(); ++i)
      q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    makeController();
    input_.q = q;
    setTarget(left_, effectorPosition(q, left_) + Eigen::Vector3d(0.1, 0.0, 0.0));
    setTarget(right_, effectorPosition(q, right_) + Eigen::Vector3d(0.0, -0.1, 0.05));
    controller_->step(input_);
    const Eigen::MatrixXd& J = controller_->taskJacobian();
    ASSERT_EQ(J.rows(), 6);
    // J N = 0 (the nullspace criterion), on the Jacobian exactly as the controller used it.
    EXPECT_LT((J * controller_->pseudoInverse().nullspace()).cwiseAbs().maxCoeff(), 1e-10);
    // Its non-zero columns are d(wrist position)/dq by central differences.
    for (int i = 0; i < q.size(); ++i)
    {
      if (J.col(i).isZero(0.0))
        continue;
      const double h = 1e-6;
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const Eigen::Vector3d d_left = (effectorPosition(qp, left_) - effectorPosition(qm, left_)) / (2 * h);
      const Eigen::Vector3d d_right = (effectorPosition(qp, right_) - effectorPosition(qm, right_)) / (2 * h);
      EXPECT_LT((J.block<3, 1>(0, i) - d_left).norm(), 1e-7) << h_.model->dofs()[i].name;
      EXPECT_LT((J.block<3, 1>(3, i) - d_right).norm(), 1e-7) << h_.model->dofs()[i].name;
    }
    // The walking DOFs are outside the IK when not walking.
    EXPECT_TRUE(J.col(dof("walk_x")).isZero(0.0));
    EXPECT_TRUE(J.col(dof("walk_yaw")).isZero(0.0));
  }
}

TEST_F(MotionControlTest, ReachesReachableTargetsExactlyWithoutWalking)
{
  const Eigen::Vector3d left = reachablePoint(left_, -1.0, -0.7);
  const Eigen::Vector3d right = reachablePoint(right_, -0.6, -1.2);
  setTarget(left_, left);
  setTarget(right_, right);
  bool walked = false;
  for (int k = 0; k < 5000; ++k)
    walked = cycle().walking || walked;
  EXPECT_FALSE(walked);
  EXPECT_LT((effectorPosition(input_.q, left_) - left).norm(), 1e-6);
  EXPECT_LT((effectorPosition(input_.q, right_) - right).norm(), 1e-6);
  EXPECT_EQ(input_.q[dof("walk_x")], 0.0);
}

// A hand held back (here: the plant does not move for 0.5 s, as an arm at a joint limit or pushed
// by the avoidance) keeps its trajectory point within max_effector_speed / tracking_gain (header,
// step 2). When the task interval then moves the commanded target behind the hand, the hand
// turns back within that lead instead of being pulled on by a trajectory that ran ahead.
// Several distances behind: the low pass's step and the feedback balance at one of them.
TEST_F(MotionControlTest, AHandHeldBackDoesNotLeaveItsTrajectoryRunningAhead)
{
  h_.config.walking.enabled = false;
  const double max_lead = h_.config.max_effector_speed / h_.config.tracking_gain;
  for (const double behind : {0.02, 0.05, 0.1})
  {
    makeController();
    const Eigen::Vector3d start = effectorPosition(input_.q, left_);
    const Eigen::Vector3d target = reachablePoint(left_, -1.4, -0.3);
    ASSERT_GT((target - start).norm(), 0.2);
    setTarget(left_, target);
    const Eigen::VectorXd held = input_.q;
    double lead = 0.0;
    for (int k = 0; k < 500; ++k)
    {
      input_.q = held;
      const MotionControlOutput& out = controller_->step(input_);
      lead = std::max(lead, (out.effectors[left_].trajectory - out.effectors[left_].position).norm());
    }
    EXPECT_LE(lead, max_lead * (1.0 + 1e-9));
    EXPECT_GT(lead, 0.5 * max_lead);  // the bound is what limits it

    // Released, with the commanded target `behind` the hand (toward where it started).
    const Eigen::Vector3d released = effectorPosition(input_.q, left_);
    const Eigen::Vector3d back = (start - target).normalized();
    input_.effectors[left_].interval = spannedBox(released + behind * back - target);
    double overshoot = 0.0;  // m, how far the hand went on away from the commanded target
    for (int k = 0; k < 2000; ++k)
    {
      cycle();
      overshoot = std::max(overshoot, -(effectorPosition(input_.q, left_) - released).dot(back));
    }
    // At most the lead it was released with (unbounded, the trajectory would have run on by up to
    // max_effector_speed times the 0.5 s held).
    EXPECT_LE(overshoot, max_lead) << behind << " m behind: pulled on away from the commanded target";
    EXPECT_LT((effectorPosition(input_.q, left_) - (released + behind * back)).norm(), 1e-3)
        << behind << " m behind: the commanded target is not reached";
  }
}

TEST_F(MotionControlTest, EffectorSpeedStaysWithinTheTrajectoryBound)
{
  const Eigen::Vector3d start = effectorPosition(input_.q, left_);
  setTarget(left_, reachablePoint(left_, -1.4, -0.3));
  ASSERT_GT((input_.effectors[left_].target - start).norm(), 0.2);
  double max_speed = 0.0;
  Eigen::Vector3d previous = start;
  for (int k = 0; k < 6000; ++k)
  {
    cycle();
    const Eigen::Vector3d x = effectorPosition(input_.q, left_);
    max_speed = std::max(max_speed, (x - previous).norm() / input_.dt);
    previous = x;
  }
  EXPECT_LE(max_speed, h_.config.max_effector_speed * (1.0 + 1e-6));
  EXPECT_GT(max_speed, 0.5 * h_.config.max_effector_speed);  // the bound is what limits it
  EXPECT_LT((previous - input_.effectors[left_].target).norm(), 1e-6);
}

TEST_F(MotionControlTest, ChangingTheJointCenterMovesThePostureButNotTheEffector)
{
  setTarget(left_, reachablePoint(left_, -0.9, -1.0));
  setTarget(right_, reachablePoint(right_, -0.7, -1.1));
  run(4.0);
  const Eigen::Vector3d left0 = effectorPosition(input_.q, left_);
  const Eigen::Vector3d right0 = effectorPosition(input_.q, right_);
  ASSERT_LT((left0 - input_.effectors[left_].target).norm(), 1e-6);
  const Eigen::VectorXd q0 = input_.q;

  // Shift the joint center (as the collision avoidance does through eq. 9).
  input_.joint_center[dof("l_shoulder_roll")] += 0.3;
  input_.joint_center[dof("l_shoulder_yaw")] -= 0.3;
  input_.joint_center[dof("r_shoulder_yaw")] += 0.3;
  input_.joint_center[dof("body_pitch")] += 0.2;
  input_.joint_center[dof("body_yaw")] += 0.2;
  double max_move = 0.0;
  for (int k = 0; k < 2000; ++k)
  {
    cycle();
    max_move = std::max(max_move, (effectorPosition(input_.q, left_) - left0).norm());
    max_move = std::max(max_move, (effectorPosition(input_.q, right_) - right0).norm());
  }
  RecordProperty("max_effector_motion_m", std::to_string(max_move));
  std::printf("nullspace motion: posture change %.4f rad, max effector motion %.3g m\n", (input_.q - q0).norm(),
              max_move);
  EXPECT_GT((input_.q - q0).norm(), 0.1);
  EXPECT_LT(max_move, 1e-6);
}

TEST_F(MotionControlTest, WithoutTargetsEveryDofFollowsTheJointCenter)
{
  // Fig. 5a: no target, no task: the posture is the joint center alone.
  std::mt19937 rng(5);
  Eigen::VectorXd q = h_.robot.rest_posture;
  for (int i = 0; i < q.size(); ++i)
  {
    const Dof& d = h_.model->dofs()[i];
    if (d.name.rfind("walk_", 0) == 0)
      continue;
    q[i] = std::uniform_real_distribution<double>(d.lower, d.upper)(rng);
  }
  input_.q = q;
  Eigen::VectorXd center = h_.robot.rest_posture;
  center[dof("l_elbow")] = -1.5;
  center[dof("head_yaw")] = 0.5;
  input_.joint_center = center;
  run(6.0);
  for (int i = 0; i < q.size(); ++i)
  {
    if (h_.model->dofs()[i].name.rfind("walk_", 0) == 0)
      EXPECT_EQ(input_.q[i], q[i]) << "walking DOFs never move without walking";
    else
      EXPECT_NEAR(input_.q[i], center[i], 1e-6) << h_.model->dofs()[i].name;
  }
}

// Section III.A's joint limit avoidance term of H (motion_control.h, step 3), one DOF at a time:
// zero over the middle of the range and at the joint center, pointing away from the nearer
// limit in the borders, continuous, and the derivative (central differences) of the border
// potential 1/2 w (distance beyond the border edge)^2.
TEST(JointLimitAvoidanceTest, GradientIsZeroInTheMiddleAndPointsAwayFromTheLimits)
{
  const double lower = -1.6, upper = 0.35, border = 0.3, weight = 8.0;
  const double width = border * (upper - lower);
  const double middle = 0.5 * (lower + upper);
  auto gradient = [&](double q, double center) {
    return jointLimitAvoidanceGradient(q, center, lower, upper, border, weight);
  };
  // The potential from its definition: the squared distance beyond the nearer border edge,
  // an edge never nearer the middle than the joint center.
  auto potential = [&](double q, double center) {
    const double edge_lo = std::min(lower + width, center);
    const double edge_hi = std::max(upper - width, center);
    const double beyond = std::max(0.0, edge_lo - q) + std::max(0.0, q - edge_hi);
    return 0.5 * weight * beyond * beyond;
  };
  for (double q = lower + width; q <= upper - width; q += 0.01)
    EXPECT_EQ(gradient(q, middle), 0.0) << q;
  EXPECT_NEAR(gradient(upper, middle), weight * width, 1e-12);   // in the upper border: > 0, so
  EXPECT_NEAR(gradient(lower, middle), -weight * width, 1e-12);  // xi = -gain dH/dq points inward
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> in_range(lower, upper);
  const double h = 1e-6;
  for (int k = 0; k < 1000; ++k)
  {
    const double center = in_range(rng);
    EXPECT_EQ(gradient(center, center), 0.0) << "at its joint center a DOF feels no limit term";
    const double q = in_range(rng);
    const double numeric = (potential(q + h, center) - potential(q - h, center)) / (2.0 * h);
    EXPECT_NEAR(gradient(q, center), numeric, 1e-6) << "q " << q << " center " << center;
    EXPECT_NEAR(gradient(q + 1e-9, center), gradient(q, center), 1e-7) << "continuous at " << q;
    EXPECT_GE(gradient(q, center) * (q - center), 0.0) << "never pulls away from the joint center";
  }
}

// Random target 47 of the experiment (random_targets --cores --seed 1; avoidance never active,
// every pair more than 80 mm apart): high up to the right and behind. Without the joint limit
// avoidance the task drives r_shoulder_roll into its limit on the way (the arm raised sideways),
// the robot walks under the target, and the hand settles about 86 mm below it with the roll
// and r_shoulder_yaw at their limits, where no feasible motion brings it closer (out_of_reach),
// though from the rest posture, with the base where it stands, a posture reaches it exactly.
// With it the redundancy keeps the roll out of its limit and the target is reached.
TEST_F(MotionControlTest, HighTargetBesideTheShoulderIsReachedNotLeftAtTheShoulderRollLimit)
{
  const TargetRunConfig judge = experimentJudge();
  const Eigen::Vector3d target(-0.406, -0.831, 1.380);
  const double border = h_.config.joint_limit_border;
  ASSERT_GT(border, 0.0) << "the shipped configuration has the joint limit avoidance on";
  auto reach = [&](double limit_border, double* roll) {
    h_.config.joint_limit_border = limit_border;
    makeController();
    setTarget(right_, target);
    run(judge.time_limit);
    *roll = input_.q[dof("r_shoulder_roll")];
    return (effectorPosition(input_.q, right_) - target).norm();
  };
  double roll_without = 0.0, roll_with = 0.0;
  const double without = reach(0.0, &roll_without);
  const double with = reach(border, &roll_with);
  std::printf("high target beside the shoulder: without the limit term %.4f m off (r_shoulder_roll %.3f), "
              "with it %.2g m off (r_shoulder_roll %.3f)\n",
              without, roll_without, with, roll_with);
  const Dof& roll = h_.model->dofs()[dof("r_shoulder_roll")];
  // Without the term the arm used to stop at the roll limit, a local minimum; the walk's one
  // re-reach from the anchor (header, Walking) now gets out of it too, so only the term's own
  // result is asserted.
  EXPECT_LT(with, judge.reach_tolerance);
  EXPECT_GT(roll_with, roll.lower + 1e-3);
}

// Where the collision avoidance holds an effector (a task interval's displacement of at least
// joint_limit_avoidance.fade_displacement) the joint limit term steps back (motion_control.h,
// step 3): the same inputs give the same motion with the term on and off. Without a
// displacement it moves the DOFs out of their borders while the hand holds its target.
TEST_F(MotionControlTest, JointLimitTermStepsBackWhereTheAvoidanceHoldsTheHand)
{
  const double border = h_.config.joint_limit_border;
  const double fade = h_.config.joint_limit_fade;
  struct Result
  {
    Eigen::VectorXd q;
    double hand_motion;
  };
  auto hold = [&](double limit_border, double displacement) {
    h_.config.joint_limit_border = limit_border;
    makeController();
    Eigen::VectorXd q = h_.robot.rest_posture;
    q[dof("r_shoulder_roll")] = -1.45;  // inside the border of its lower limit (-1.6)
    q[dof("r_elbow")] = -2.3;           // and of its lower limit (-2.5)
    input_.q = q;
    const Eigen::Vector3d start = effectorPosition(q, right_);
    setTarget(right_, start);
    TaskInterval& interval = input_.effectors[static_cast<std::size_t>(right_)].interval;
    interval.displacement = Eigen::Vector3d(0.0, -displacement, 0.0);
    interval.lower = Eigen::Vector3d(0.0, -displacement, 0.0);
    interval.upper = Eigen::Vector3d::Zero();
    run(3.0);
    return Result{input_.q, (effectorPosition(input_.q, right_) - start - interval.displacement).norm()};
  };
  const Result held_on = hold(border, fade);
  const Result held_off = hold(0.0, fade);
  EXPECT_LT((held_on.q - held_off.q).cwiseAbs().maxCoeff(), 1e-12) << "the term acted inside the yellow zone";
  const Result free_on = hold(border, 0.0);
  const Result free_off = hold(0.0, 0.0);
  const int roll = dof("r_shoulder_roll");
  const int elbow = dof("r_elbow");
  std::printf("limit term, hand held: r_shoulder_roll %.3f (without the term %.3f), r_elbow %.3f (%.3f), hand %.2g m "
              "off\n",
              free_on.q[roll], free_off.q[roll], free_on.q[elbow], free_off.q[elbow], free_on.hand_motion);
  EXPECT_GT(free_on.q[roll] - free_off.q[roll], 0.01) << "the limit term did not act";
  EXPECT_LT(free_on.hand_motion, 1e-4) << "the term moved the hand (it acts in the nullspace only)";
}

TEST_F(MotionControlTest, TaskIntervalMovesTheCommandedTarget)
{
  // A fixed displacement holds the hand short of its target: on a standing robot (walking would
  // take the stalled hand elsewhere).
  h_.config.walking.enabled = false;
  makeController();
  const Eigen::Vector3d target = reachablePoint(left_, -0.9, -1.0);
  setTarget(left_, target);
  TaskInterval& interval = input_.effectors[left_].interval;
  interval = spannedBox(Eigen::Vector3d(0.02, -0.005, 0.01));
  run(4.0);
  const MotionControlOutput& out = cycle();
  const Eigen::Vector3d expected = target + Eigen::Vector3d(0.02, -0.005, 0.01);  // x_task + x_disp
  EXPECT_LT((out.effectors[left_].commanded_target - expected).norm(), 1e-12);
  EXPECT_LT((effectorPosition(input_.q, left_) - expected).norm(), 1e-6);
  EXPECT_LT((out.effectors[left_].target - target).norm(), 1e-12);
}

TEST_F(MotionControlTest, LimitsHoldUnderRandomAndNonFiniteInputs)
{
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Eigen::VectorXd lower = h_.model->lowerLimits();
  const Eigen::VectorXd upper = h_.model->upperLimits();
  const Eigen::VectorXd vmax = h_.model->velocityLimits();
  auto weird = [&](double normal) {
    const double r = unit(rng);
    if (r < 0.03)
      return kNan;
    if (r < 0.05)
      return kInf;
    if (r < 0.06)
      return -kInf;
    return normal;
  };
  int ok_cycles = 0;
  bool have_previous = false;  // the last cycle commanded motion (status Ok)
  Eigen::VectorXd previous = input_.q;
  for (int k = 0; k < 20000; ++k)
  {
    // Every few hundred cycles new random inputs: targets near and far, intervals, joint
    // centers outside the limits, non-finite values, measurement noise, bad dt, e-stop.
    if (k % 200 == 0)
    {
      for (auto& e : input_.effectors)
      {
        e.has_target = unit(rng) < 0.8;
        const double reach = unit(rng) < 0.3 ? 10.0 : 0.6;
        e.target = Eigen::Vector3d(weird(reach * (2 * unit(rng) - 1)), weird(reach * (2 * unit(rng) - 1)),
                                   weird(1.0 + reach * (2 * unit(rng) - 1)));
        e.interval.lower = -0.05 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
        e.interval.upper = 0.05 * Eigen::Vector3d(unit(rng), unit(rng), weird(unit(rng)));
        e.interval.displacement = 0.1 * Eigen::Vector3d(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5);
        if (unit(rng) < 0.1)
          e.interval.lower.x() = 0.01;  // invalid box
      }
      for (int i = 0; i < input_.joint_center.size(); ++i)
        input_.joint_center[i] = weird(std::max(-5.0, lower[i]) - 0.5 + (std::min(5.0, upper[i]) - std::max(-5.0, lower[i]) + 1.0) * unit(rng));
      input_.emergency_stop = unit(rng) < 0.1;
    }
    const double r = unit(rng);
    input_.dt = r < 0.002 ? kNan : r < 0.004 ? 0.0 : r < 0.006 ? -1e-3 : r < 0.01 ? 0.02 : 1e-3;
    Eigen::VectorXd measured = input_.q;
    if (unit(rng) < 0.01)
      measured[static_cast<Eigen::Index>(unit(rng) * measured.size())] = kNan;
    if (unit(rng) < 0.01)  // a measurement outside the limits
      measured[dof("l_elbow")] = 0.2;
    const Eigen::VectorXd q_ref = measured.cwiseMax(lower).cwiseMin(upper);
    MotionControlInput in = input_;
    in.q = measured;
    const MotionControlOutput& out = controller_->step(in);
    ASSERT_NE(out.status, MotionControlStatus::NoState);
    ASSERT_TRUE(out.q_cmd.allFinite()) << "cycle " << k;
    ASSERT_TRUE(out.qdot_cmd.allFinite()) << "cycle " << k;
    for (int i = 0; i < out.q_cmd.size(); ++i)
    {
      ASSERT_GE(out.q_cmd[i], lower[i]) << h_.model->dofs()[i].name << " cycle " << k;
      ASSERT_LE(out.q_cmd[i], upper[i]) << h_.model->dofs()[i].name << " cycle " << k;
      ASSERT_LE(std::abs(out.qdot_cmd[i]), vmax[i] * (1 + 1e-12)) << h_.model->dofs()[i].name << " cycle " << k;
      if (out.status == MotionControlStatus::Ok)
      {
        // One velocity step from where the step starts, which is within command_lead steps of
        // the measurement (header, step 1).
        ASSERT_LE(std::abs(out.q_cmd[i] - q_ref[i]),
                  (1.0 + h_.config.command_lead) * vmax[i] * in.dt * (1 + 1e-9) + 1e-15)
            << h_.model->dofs()[i].name << " cycle " << k;
        if (have_previous)
        {
          ASSERT_LE(std::abs(out.q_cmd[i] - previous[i]), vmax[i] * in.dt * (1 + 1e-9) + 1e-15 +
                                                            std::max(0.0, std::abs(q_ref[i] - previous[i]) -
                                                                              h_.config.command_lead * vmax[i] * in.dt))
              << h_.model->dofs()[i].name << " cycle " << k << ": the command jumps";
        }
      }
    }
    have_previous = out.status == MotionControlStatus::Ok;
    previous = out.q_cmd;
    if (out.status == MotionControlStatus::Ok)
    {
      ++ok_cycles;
      input_.q = out.q_cmd;
    }
    else if (out.status == MotionControlStatus::EmergencyStop)
    {
      ASSERT_TRUE(out.qdot_cmd.isZero(0.0));
      input_.q = out.q_cmd;
    }
    else
    {
      ASSERT_EQ(out.status, MotionControlStatus::Holding);
      ASSERT_TRUE(out.qdot_cmd.isZero(0.0));
      ASSERT_NE(out.refused & (kRefusedJointState | kRefusedDt), 0u);
    }
  }
  EXPECT_GT(ok_cycles, 10000);
}

TEST_F(MotionControlTest, NonFiniteInputsAreRefusedAndNeverPropagated)
{
  // No valid measurement ever: no command.
  input_.q[0] = kNan;
  EXPECT_EQ(controller_->step(input_).status, MotionControlStatus::NoState);
  input_.q = h_.robot.rest_posture;

  const Eigen::Vector3d target = reachablePoint(left_, -0.9, -1.0);
  setTarget(left_, target);
  run(0.5);

  // A NaN target keeps the last valid one; the arm keeps going there.
  input_.effectors[left_].target = Eigen::Vector3d(kNan, 0.0, 1.0);
  const MotionControlOutput& out = cycle();
  EXPECT_NE(out.refused & kRefusedTarget, 0u);
  EXPECT_EQ(out.refused_effector, left_);
  EXPECT_EQ(out.effectors[left_].target, target);
  EXPECT_EQ(out.status, MotionControlStatus::Ok);
  run(4.0);
  EXPECT_LT((effectorPosition(input_.q, left_) - target).norm(), 1e-6);

  // A NaN joint center keeps the last valid one.
  input_.joint_center[dof("head_yaw")] = kInf;
  EXPECT_NE(cycle().refused & kRefusedJointCenter, 0u);
  EXPECT_NEAR(input_.q[dof("head_yaw")], h_.robot.rest_posture[dof("head_yaw")], 1e-9);
  input_.joint_center = h_.robot.rest_posture;

  // A NaN measurement holds the last command at zero velocity.
  const Eigen::VectorXd last = cycle().q_cmd;
  MotionControlInput bad = input_;
  bad.q[dof("l_elbow")] = kNan;
  const MotionControlOutput& held = controller_->step(bad);
  EXPECT_EQ(held.status, MotionControlStatus::Holding);
  EXPECT_NE(held.refused & kRefusedJointState, 0u);
  EXPECT_EQ(held.q_cmd, last);
  EXPECT_TRUE(held.qdot_cmd.isZero(0.0));
  // A bad interval is refused: a box that does not hold 0, a displacement outside its box, and
  // a displacement that would command the hand further than a target may be.
  input_.effectors[left_].interval.upper = Eigen::Vector3d(-0.01, 0.0, 0.0);
  EXPECT_NE(cycle().refused & kRefusedInterval, 0u);
  input_.effectors[left_].interval = spannedBox(Eigen::Vector3d(0.02, 0.0, 0.0));
  input_.effectors[left_].interval.displacement.x() = 0.03;
  EXPECT_NE(cycle().refused & kRefusedInterval, 0u);
  input_.effectors[left_].interval = spannedBox(Eigen::Vector3d(100.0, 0.0, 0.0));
  EXPECT_NE(cycle().refused & kRefusedInterval, 0u);
  input_.effectors[left_].interval = spannedBox(Eigen::Vector3d(0.02, 0.0, 0.0));
  EXPECT_EQ(cycle().refused & kRefusedInterval, 0u);
}

TEST_F(MotionControlTest, TargetFarFromTheEffectorIsRefusedAndTheCommandNeverJumps)
{
  // A bad target: a target 100 m away (the robot would walk off) is refused; the last valid target
  // stays; the command moves at most velocity limit x dt per cycle throughout.
  const Eigen::VectorXd vmax = h_.model->velocityLimits();
  const Eigen::Vector3d target = reachablePoint(left_, -0.9, -1.0);
  setTarget(left_, target);
  Eigen::VectorXd last = controller_->step(input_).q_cmd;
  input_.q = last;
  auto checkedCycle = [&](unsigned expect_refused) {
    const MotionControlOutput& out = cycle();
    EXPECT_TRUE(out.q_cmd.allFinite());
    EXPECT_TRUE(((out.q_cmd - last).cwiseAbs().array() <= vmax.array() * input_.dt * (1 + 1e-9) + 1e-15).all());
    if (expect_refused)
    {
      EXPECT_NE(out.refused & expect_refused, 0u);
    }
    last = out.q_cmd;
    return out;
  };
  for (int k = 0; k < 200; ++k)
    checkedCycle(0);
  const Eigen::Vector3d far = effectorPosition(input_.q, left_) + Eigen::Vector3d(100.0, 0.0, 0.0);
  input_.effectors[left_].target = far;
  for (int k = 0; k < 100; ++k)
  {
    const MotionControlOutput out = checkedCycle(kRefusedTargetDistance);
    EXPECT_EQ(out.refused_effector, left_);
    EXPECT_EQ(out.effectors[left_].target, target) << "the last valid target stays";
    EXPECT_FALSE(out.walking);
  }
  // Just inside max_target_distance: accepted.
  const Eigen::Vector3d effector = effectorPosition(input_.q, left_);
  const Eigen::Vector3d near = effector + Eigen::Vector3d(0.0, 0.0, 0.99 * h_.robot.input_checks.max_target_distance);
  input_.effectors[left_].target = near;
  EXPECT_EQ(checkedCycle(0).effectors[left_].target, near);
  // Back to the first target; it is reached.
  input_.effectors[left_].target = target;
  for (int k = 0; k < 5000; ++k)
    checkedCycle(0);
  EXPECT_LT((effectorPosition(input_.q, left_) - target).norm(), 1e-4);
}

TEST_F(MotionControlTest, EmergencyStopHoldsEveryDofUntilReleased)
{
  setTarget(left_, reachablePoint(left_, -1.4, -0.3));
  setTarget(right_, reachablePoint(right_, -1.4, -0.3));
  run(0.3);  // moving now
  input_.emergency_stop = true;
  const Eigen::VectorXd at_stop = input_.q;
  for (int k = 0; k < 500; ++k)
  {
    const MotionControlOutput& out = cycle();
    ASSERT_EQ(out.status, MotionControlStatus::EmergencyStop);
    ASSERT_EQ(out.q_cmd, at_stop);
    ASSERT_TRUE(out.qdot_cmd.isZero(0.0));
    ASSERT_FALSE(out.walking);
  }
  input_.emergency_stop = false;
  // Released: it moves again, starting smoothly from where it stood.
  const MotionControlOutput& out = cycle();
  EXPECT_EQ(out.status, MotionControlStatus::Ok);
  const Eigen::VectorXd vmax = h_.model->velocityLimits();
  EXPECT_TRUE(((out.q_cmd - at_stop).cwiseAbs().array() <= vmax.array() * input_.dt + 1e-15).all());
  run(4.0);
  EXPECT_LT((effectorPosition(input_.q, left_) - input_.effectors[left_].target).norm(), 1e-6);
}

// The emergency hold is a posture the robot is in: the measured joint state of the cycle the
// stop began in, not the reference, which leads a lagging measurement by up to command_lead
// steps (here the joint states come two cycles late, as over a real loop).
TEST_F(MotionControlTest, EmergencyStopHoldsTheMeasuredPostureNotTheLead)
{
  MotionController controller(h_.model, h_.robot, h_.config);
  MotionControlInput input = controller.makeInput();
  input.effectors[static_cast<std::size_t>(left_)].has_target = true;
  input.effectors[static_cast<std::size_t>(left_)].target = reachablePoint(left_, -1.6, -0.2);
  Eigen::VectorXd sent_before = input.q, sent_last = input.q;
  for (int k = 0; k < 300; ++k)  // moving, the measurement two cycles behind the command
  {
    input.q = sent_before;
    const MotionControlOutput& out = controller.step(input);
    sent_before = sent_last;
    sent_last = out.q_cmd;
  }
  input.q = sent_before;
  ASSERT_GT((sent_last - input.q).norm(), 1e-6) << "the command must lead the measurement for this test";
  input.emergency_stop = true;
  const Eigen::VectorXd measured = input.q;
  for (int k = 0; k < 10; ++k)
  {
    const MotionControlOutput& out = controller.step(input);
    ASSERT_EQ(out.status, MotionControlStatus::EmergencyStop);
    EXPECT_EQ(out.q_cmd, measured) << "cycle " << k;
    EXPECT_TRUE(out.qdot_cmd.isZero(0.0));
    input.q = out.q_cmd;  // the robot settles where it was commanded to hold
  }
}

// Section IV: a target out of reach ends at the nearest reachable point, approached
// monotonically (no oscillation), and the motion dies out. Straight up (walking enabled: the
// paper's rule may walk on the way, and walking must then have ended) and far in front with
// walking disabled.
TEST_F(MotionControlTest, OutOfReachTargetSettlesAtTheNearestPointWithoutOscillation)
{
  // Settled, as the experiment judges it (config/experiment.yaml, target_run): slower than
  // settle_speed at the end of its time_limit. The last stretch toward the nearest point of a
  // target far out of reach is slow by design: the Cartesian command is limited to the trajectory's
  // max_speed along the line to the target, so the part of the error the arm can still remove gets
  // a share max_speed |e_removable| / |e| (a time constant of about 3 s for the overhead case).
  const TargetRunConfig judge = experimentJudge();
  const int cycles = static_cast<int>(std::lround(judge.time_limit / input_.dt));
  const int last_second = cycles - static_cast<int>(std::lround(1.0 / input_.dt));
  struct Case
  {
    Eigen::Vector3d offset;  // from the left shoulder
    bool walking;
  };
  for (const Case& c : {Case{Eigen::Vector3d(0.0, 0.0, 2.0), true}, Case{Eigen::Vector3d(1.5, 0.3, 0.3), false}})
  {
    h_.config.walking.enabled = c.walking;
    makeController();
    const Eigen::Vector3d shoulder =
        h_.model->makeState().link_poses[static_cast<std::size_t>(h_.model->linkIndex("l_shoulder_pitch_link"))]
            .translation();
    const Eigen::Vector3d target = shoulder + c.offset;
    setTarget(left_, target);
    double previous = (effectorPosition(input_.q, left_) - target).norm();
    const double initial = previous;
    double max_increase = 0.0;
    double closest = initial;  // the nearest the hand came
    Eigen::Vector3d x_prev = effectorPosition(input_.q, left_);
    double speed = 0.0;
    bool walked = false;
    bool walking = false;
    double joint_speed = 0.0;  // over the last second
    for (int k = 0; k < cycles; ++k)
    {
      const MotionControlOutput& out = cycle();
      walking = out.walking;
      walked = walking || walked;
      if (k >= last_second)
        joint_speed = std::max(joint_speed, out.qdot_cmd.cwiseAbs().maxCoeff());
      const Eigen::Vector3d x = effectorPosition(input_.q, left_);
      const double distance = (x - target).norm();
      max_increase = std::max(max_increase, distance - previous);
      closest = std::min(closest, distance);
      previous = distance;
      speed = (x - x_prev).norm() / input_.dt;
      x_prev = x;
    }
    std::printf("out of reach (%.1f %.1f %.1f): distance %.4f m from %.4f, final speed %.3g m/s, joints %.3g, max "
                "step increase %.3g m, walked %.4f m\n",
                c.offset.x(), c.offset.y(), c.offset.z(), previous, initial, speed, joint_speed, max_increase,
                std::hypot(input_.q[dof("walk_x")], input_.q[dof("walk_y")]));
    if (c.walking)
    {
      // The hand stalls below the target and walks under it; walking must then have ended, and
      // walking on (the base carried the rest of the horizontal error h, the distance d becoming
      // sqrt(d^2 - h^2)) brings it no closer than the experiment's reach_tolerance: its
      // out_of_reach criterion. The base stops once its walk has ended, not when it has settled
      // exactly under the target (docs/method.md, departure 4).
      EXPECT_FALSE(walking);
      const Eigen::Vector3d error = target - effectorPosition(input_.q, left_);
      const double h = error.head<2>().norm(), d = error.norm();
      EXPECT_LT(d - std::sqrt(d * d - h * h), judge.reach_tolerance) << "walking would have brought it closer";
    }
    else
    {
      EXPECT_FALSE(walked);
      EXPECT_EQ(input_.q[dof("walk_x")], 0.0);
    }
    if (walked)
    {
      // A walk that does not help releases the hand once to reach again from elsewhere (header,
      // Walking): the distance may grow meanwhile, but it ends at the nearest it has been.
      EXPECT_LT(previous, closest + 1e-6) << "it ended further than it had been";
    }
    else
    {
      EXPECT_LT(max_increase, 1e-9) << "the distance to the target never grows";
    }
    EXPECT_LT(speed, judge.settle_speed) << "not settled within the experiment's time limit";
    // Also in joint space: a period-2 chatter of the joints moves the wrist very little.
    EXPECT_LT(joint_speed, 1e-3) << "joints still moving (rad/s, m/s)";
    EXPECT_LT(previous, initial - 0.3);
    // First-order optimality: no DOF that can still move reduces the distance.
    const Eigen::Vector3d x = effectorPosition(input_.q, left_);
    const Eigen::Vector3d direction = (target - x).normalized();
    Eigen::MatrixXd J(3, h_.model->dofCount());
    h_.model->pointJacobian(state_, controller_->effector(left_).link_index, x, J);
    for (int i = 0; i < J.cols(); ++i)
    {
      const Dof& d = h_.model->dofs()[i];
      // Walking DOFs: what walking on would gain is checked above.
      if (d.name.rfind("walk_", 0) == 0)
        continue;
      const double rate = direction.dot(J.col(i));  // distance decrease per unit q_i increase
      const bool blocked = (rate > 0 && input_.q[i] >= d.upper - 1e-9) || (rate < 0 && input_.q[i] <= d.lower + 1e-9);
      if (!blocked)
      {
        EXPECT_LT(std::abs(rate), 2e-3) << d.name << " could still bring the wrist closer";
      }
    }
  }
}

// Random target 4 of the experiment (random_targets --seed 1): up and out to the right, beyond
// reach. Locking every DOF that violated its bound in one pass also locked DOFs that fitted once
// the others were held; the locked set then switched between cycles and the arm never settled
// (in the pipeline r_shoulder_pitch and r_elbow chattered at their limits, +-0.004 rad, for the
// experiment's whole time limit; in this loop, before the fix, joints still moved at up to
// 2.5 rad/s in the last second). The IK releases such DOFs (step 4), and the arm settles.
TEST_F(MotionControlTest, ArmStretchedAgainstItsJointLimitsSettles)
{
  // A standing robot: with walking the target is reached and no joint stays at its limit.
  h_.config.walking.enabled = false;
  makeController();
  const TargetRunConfig judge = experimentJudge();
  const int cycles = static_cast<int>(std::lround(judge.time_limit / input_.dt));
  const int last_second = cycles - static_cast<int>(std::lround(1.0 / input_.dt));
  setTarget(right_, Eigen::Vector3d(0.562, -0.381, 1.257));
  double joint_speed = 0.0;  // over the last second, rad/s (m/s for the walking DOFs)
  double speed = 0.0;
  Eigen::Vector3d x_prev = effectorPosition(input_.q, right_);
  for (int k = 0; k < cycles; ++k)
  {
    const MotionControlOutput& out = cycle();
    if (k >= last_second)
      joint_speed = std::max(joint_speed, out.qdot_cmd.cwiseAbs().maxCoeff());
    const Eigen::Vector3d x = effectorPosition(input_.q, right_);
    speed = (x - x_prev).norm() / input_.dt;
    x_prev = x;
  }
  int at_limit = 0;
  for (const char* name : {"r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw", "r_elbow"})
  {
    const Dof& d = h_.model->dofs()[dof(name)];
    const double q = input_.q[dof(name)];
    at_limit += (q <= d.lower + 1e-6 || q >= d.upper - 1e-6) ? 1 : 0;
  }
  std::printf("against the limits: %d arm joints at a limit, final speed %.3g m/s, joints %.3g rad/s\n", at_limit, speed,
              joint_speed);
  EXPECT_GE(at_limit, 1) << "the case this test is about: out of reach, the arm against a joint limit";
  EXPECT_LT(speed, judge.settle_speed) << "not settled within the experiment's time limit";
  EXPECT_LT(joint_speed, 1e-3) << "joints still moving (chatter at the limits)";
}

TEST_F(MotionControlTest, DoesNotWalkWhenDisabled)
{
  h_.config.walking.enabled = false;
  makeController();
  setTarget(left_, effectorPosition(input_.q, left_) + Eigen::Vector3d(1.0, 0.0, 0.2));
  for (int k = 0; k < 5000; ++k)
    ASSERT_FALSE(cycle().walking);
  EXPECT_EQ(input_.q[dof("walk_x")], 0.0);
  EXPECT_EQ(input_.q[dof("walk_y")], 0.0);
  EXPECT_EQ(input_.q[dof("walk_yaw")], 0.0);
}

// Section IV: a target in front beyond reach makes the robot walk, stop walking and
// reach it.
TEST_F(MotionControlTest, WalksToATargetBeyondReachThenReachesIt)
{
  const Eigen::Vector3d target = reachablePoint(left_, -1.2, -0.6) + Eigen::Vector3d(0.5, 0.0, 0.0);
  setTarget(left_, target);
  const WalkingConfig& w = h_.config.walking;
  double first_walk = -1.0;
  double stopped_walking = -1.0;
  double max_walk_speed = 0.0;
  double t = 0.0;
  for (int k = 0; k < 20000; ++k)
  {
    const MotionControlOutput& out = cycle();
    t += input_.dt;
    if (out.walking && first_walk < 0)
      first_walk = t;
    if (!out.walking)
    {
      ASSERT_TRUE(out.walk_velocity.isZero(0.0)) << "walking DOFs move only while walking";
    }
    if (first_walk > 0 && !out.walking && stopped_walking < 0)
      stopped_walking = t;
    if (out.walking)
      stopped_walking = -1.0;
    max_walk_speed = std::max(max_walk_speed, out.walk_velocity.head<2>().cwiseAbs().maxCoeff());
  }
  const double error = (effectorPosition(input_.q, left_) - target).norm();
  std::printf("walking: started %.3f s, stopped %.3f s, walk_x %.3f m, walk_y %.3f, yaw %.3f, final error %.3g m, "
              "l_elbow %.3f\n",
              first_walk, stopped_walking, input_.q[dof("walk_x")], input_.q[dof("walk_y")],
              input_.q[dof("walk_yaw")], error, input_.q[dof("l_elbow")]);
  ASSERT_GT(first_walk, 0.0) << "never walked";
  EXPECT_GE(first_walk, w.stall_time);
  EXPECT_GT(stopped_walking, first_walk) << "never stopped walking";
  EXPECT_GT(input_.q[dof("walk_x")], 0.2);
  EXPECT_LE(max_walk_speed, w.max_speed * (1 + 1e-12));
  EXPECT_LT(error, 1e-4);
}

// The walk trigger (Section IV, "the target cannot be reached and the position error exceeds a
// threshold") is a stalled hand. With the paper's 50 mm as the threshold a target a little beyond
// the farthest point the hand reaches without walking stays short (the dead band); with the
// shipped threshold it is reached by walking. The farthest point is found by the controller
// itself, with walking off, reaching for a point 1 m ahead.
class WalkTriggerTest : public MotionControlTest
{
protected:
  // The point 30 mm (horizontally) beyond the farthest point the left hand reaches forward
  // without walking; starts the controller again with walking as configured.
  Eigen::Vector3d justBeyondReach()
  {
    const Eigen::VectorXd rest = input_.q;
    const bool walking = h_.config.walking.enabled;
    h_.config.walking.enabled = false;
    makeController();
    const Eigen::Vector3d ahead = reachablePoint(left_, -1.2, -0.6) + Eigen::Vector3d(1.0, 0.0, 0.0);
    setTarget(left_, ahead);
    run(15.0);
    const Eigen::Vector3d farthest = effectorPosition(input_.q, left_);
    Eigen::Vector3d direction = ahead - farthest;
    direction.z() = 0.0;
    h_.config.walking.enabled = walking;
    makeController();
    input_.q = rest;
    return farthest + kBeyond * direction.normalized();
  }

  // Runs `seconds`; whether it walked.
  bool runAndWatchWalking(double seconds)
  {
    bool walked = false;
    const int steps = static_cast<int>(std::lround(seconds / input_.dt));
    for (int k = 0; k < steps; ++k)
      walked = cycle().walking || walked;
    return walked;
  }

  static constexpr double kBeyond = 0.03;          // m, inside the paper's dead band
  static constexpr double kPaperThreshold = 0.05;  // m, Section IV
};

TEST_F(WalkTriggerTest, TargetInThePapersDeadBandIsReachedByWalking)
{
  ASSERT_LT(kBeyond, kPaperThreshold) << "the case must lie in the dead band";
  ASSERT_LT(h_.config.walking.threshold, kBeyond);
  const Eigen::Vector3d target = justBeyondReach();
  setTarget(left_, target);
  const bool walked = runAndWatchWalking(30.0);
  const double error = (effectorPosition(input_.q, left_) - target).norm();
  std::printf("dead band target: walked %d, walk_x %.3f m, error %.3g m\n", walked, input_.q[dof("walk_x")], error);
  EXPECT_TRUE(walked);
  EXPECT_LT(error, 1e-4);
}

TEST_F(WalkTriggerTest, ThePapersThresholdLeavesTheDeadBandShort)
{
  // The departure's measurement: with the paper's 50 mm the hand stalls 30 mm short and stays.
  h_.config.walking.threshold = kPaperThreshold;
  const Eigen::Vector3d target = justBeyondReach();
  setTarget(left_, target);
  EXPECT_FALSE(runAndWatchWalking(10.0));
  EXPECT_GT((effectorPosition(input_.q, left_) - target).norm(), 0.5 * kBeyond);
}

TEST_F(WalkTriggerTest, AHandHeldBackWalksAndAWalkThatCannotHelpEnds)
{
  // Fig. 7's start: the avoidance holds the hand back (a task interval displacing the commanded
  // target, Section III.C) from a target it could reach: the hand stalls short of it and walks.
  // Here the displacement is fixed, so walking cannot bring the hand closer: the walk ends, the
  // hand is released once to reach again from the anchor, walks once more and ends for good (no
  // run-away).
  const Eigen::Vector3d target = reachablePoint(left_, -1.2, -0.6);
  TaskInterval& interval = input_.effectors[left_].interval;
  interval.lower = Eigen::Vector3d(-0.03, 0.0, 0.0);
  interval.upper = Eigen::Vector3d::Zero();
  interval.displacement = Eigen::Vector3d(-0.03, 0.0, 0.0);
  setTarget(left_, target);
  const WalkingConfig& w = h_.config.walking;
  double first_walk = -1.0, last_walk = -1.0, t = 0.0;
  int walks = 0;  // walking switched on
  bool was_walking = false;
  const int steps = static_cast<int>(std::lround(20.0 / input_.dt));
  for (int k = 0; k < steps; ++k)
  {
    t += input_.dt;
    const bool walking = cycle().walking;
    walks += walking && !was_walking ? 1 : 0;
    was_walking = walking;
    if (walking)
    {
      last_walk = t;
      if (first_walk < 0.0)
        first_walk = t;
    }
  }
  const double walked = std::hypot(input_.q[dof("walk_x")], input_.q[dof("walk_y")]);
  std::printf("held back by a fixed interval: %d walks from %.3f s to %.3f s, %.4f m\n", walks, first_walk, last_walk,
              walked);
  EXPECT_GT(first_walk, 0.0) << "a hand held back from its target never walked";
  EXPECT_GT(first_walk, w.stall_time);
  // The walk, the release with its walk to the anchor, and the walk of the reach again: the
  // release walks without a pause, so one or two switch-ons, never more.
  EXPECT_GE(walks, 1);
  EXPECT_LE(walks, 2);
  EXPECT_LT(walked, 0.3);
  EXPECT_LT(last_walk, 12.0) << "the walk went on: it must end once it cannot help";
}

TEST_F(WalkTriggerTest, AHandPushedOnByTheBodyItWalksWithStopsTheBase)
{
  // A hand the avoidance holds in the yellow zone of a body part that walks with it (the thigh
  // of a robot whose legs are not commanded): the commanded target stays displaced from the hand
  // however far the whole body moves, so the task velocity never goes to zero. Once no walk is
  // left (the walk, the release, the walk of the reach again), the base must come to a stand
  // and walking must end, not carry on tracking that task.
  const Eigen::Vector3d target = reachablePoint(left_, -1.2, -0.6);
  const Eigen::Vector3d push(0.0, 0.03, 0.0);  // away from the target, relative to the hand
  setTarget(left_, target);
  const WalkingConfig& w = h_.config.walking;
  double last_walk = -1.0, t = 0.0;
  Eigen::Vector2d base_at_30s = Eigen::Vector2d::Zero();
  const int steps = static_cast<int>(std::lround(40.0 / input_.dt));
  for (int k = 0; k < steps; ++k)
  {
    t += input_.dt;
    input_.effectors[left_].interval = spannedBox(effectorPosition(input_.q, left_) + push - target);
    if (cycle().walking)
      last_walk = t;
    if (k + 1 == steps * 3 / 4)
      base_at_30s = Eigen::Vector2d(input_.q[dof("walk_x")], input_.q[dof("walk_y")]);
  }
  const Eigen::Vector2d base(input_.q[dof("walk_x")], input_.q[dof("walk_y")]);
  std::printf("pushed on while walking: last walk at %.3f s, base at (%.4f, %.4f) m\n", last_walk, base.x(), base.y());
  ASSERT_GT(last_walk, w.stall_time) << "a hand held back from its target never walked";
  EXPECT_LT(last_walk, 30.0) << "walking went on after every walk had ended";
  EXPECT_EQ(cycle().walk_velocity.norm(), 0.0);
  EXPECT_EQ((base - base_at_30s).norm(), 0.0) << "the base still moved in the last 10 s";
}

TEST_F(MotionControlTest, ReachableDistantTargetDoesNotTriggerWalking)
{
  const Eigen::Vector3d start = effectorPosition(input_.q, left_);
  const Eigen::Vector3d target = reachablePoint(left_, -1.6, -0.2);
  ASSERT_GT((target - start).norm(), 0.3);
  setTarget(left_, target);
  for (int k = 0; k < 4000; ++k)
    ASSERT_FALSE(cycle().walking) << "at " << k * input_.dt << " s";
  EXPECT_LT((effectorPosition(input_.q, left_) - target).norm(), 1e-4);
}

// A loop with latency: each joint state reports the command of two cycles before (the servo had
// not yet received the last one). Stepping from that measurement sends a position already sent,
// again: the hand moves at half speed, far behind where a loop without latency has it. Starting
// from the last command within command_lead steps of the measurement (header, step 1) tracks as
// the loop without latency does, and no command is more than 1 + command_lead velocity steps from
// the measurement it was computed from. Neither walks: a hand that lags but closes in has not
// stalled.
TEST_F(MotionControlTest, LoopLatencyDoesNotSlowTheHandOrStartWalking)
{
  const Eigen::Vector3d target = reachablePoint(left_, -1.6, -0.2);
  const Eigen::VectorXd vmax = h_.model->velocityLimits();
  constexpr int kSteps = 4000;
  // The commanded hand position of every step; latency: cycles between a command and the joint
  // state that reports it.
  auto run = [&](double lead, int latency, bool& walked, double& max_lead) {
    MotionControlConfig config = h_.config;
    config.command_lead = lead;
    MotionController controller(h_.model, h_.robot, config);
    MotionControlInput input = controller.makeInput();
    input.effectors[static_cast<std::size_t>(left_)].has_target = true;
    input.effectors[static_cast<std::size_t>(left_)].target = target;
    std::vector<Eigen::VectorXd> sent(static_cast<std::size_t>(latency), input.q);
    std::vector<Eigen::Vector3d> hand;
    walked = false;
    max_lead = 0.0;  // in velocity steps
    for (int k = 0; k < kSteps; ++k)
    {
      input.q = sent.front();
      const MotionControlOutput& out = controller.step(input);
      walked = walked || out.walking;
      for (int i = 0; i < vmax.size(); ++i)
        max_lead = std::max(max_lead, std::abs(out.q_cmd[i] - input.q[i]) / (vmax[i] * input.dt));
      sent.erase(sent.begin());
      sent.push_back(out.q_cmd);
      hand.push_back(effectorPosition(out.q_cmd, left_));
    }
    return hand;
  };
  auto max_distance = [](const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
    double d = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k)
      d = std::max(d, (a[k] - b[k]).norm());
    return d;
  };
  bool walked_perfect = false, walked_measured = false, walked_lead = false;
  double lead_perfect = 0.0, lead_measured = 0.0, lead_lead = 0.0;
  const std::vector<Eigen::Vector3d> perfect = run(h_.config.command_lead, 1, walked_perfect, lead_perfect);
  const double from_measurement = max_distance(run(0.0, 2, walked_measured, lead_measured), perfect);
  const double from_command = max_distance(run(h_.config.command_lead, 2, walked_lead, lead_lead), perfect);
  std::printf("two-cycle latency: the hand at most %.4f m from the loop without latency stepping from the "
              "measurement, %.4f m with command_lead %.1f (command at most %.2f / %.2f velocity steps from the "
              "measurement)\n",
              from_measurement, from_command, h_.config.command_lead, lead_measured, lead_lead);
  EXPECT_LT((perfect.back() - target).norm(), 1e-6);
  EXPECT_GE(h_.config.command_lead, 2.0);  // covers the two cycles of this loop
  EXPECT_GT(from_measurement, 4.0 * from_command);  // what the lead is for
  EXPECT_FALSE(walked_perfect);
  EXPECT_FALSE(walked_measured);
  EXPECT_FALSE(walked_lead);
  EXPECT_LE(lead_measured, 1.0 + 1e-9);
  EXPECT_LE(lead_lead, 1.0 + h_.config.command_lead + 1e-9);
}

TEST_F(MotionControlTest, ControlCycleDoesNotAllocate)
{
#if !SCA_COUNT_ALLOCATIONS
  GTEST_SKIP() << "malloc counting is off under the address sanitizer";
#else
  // Every branch of a cycle: the left hand held back by a fixed interval (it stalls, walks, is
  // released and reaches again), the right one out of reach (it walks), a refused joint state
  // and an emergency stop.
  setTarget(left_, reachablePoint(left_, -1.0, -0.7));
  input_.effectors[left_].interval = spannedBox(Eigen::Vector3d(-0.03, 0.0, 0.0));
  setTarget(right_, effectorPosition(input_.q, right_) + Eigen::Vector3d(1.0, -0.5, 0.5));  // out of reach: walks
  run(0.1);
  MotionControlInput stale = input_;
  stale.q[0] = kNan;
  bool walked = false;
  double released = 0.0;  // the largest distance the left hand got from its commanded target
  sca_test::startCountingAllocations();
  for (int k = 0; k < 12000; ++k)
  {
    const MotionControlOutput& out = controller_->step(input_);
    input_.q = out.q_cmd;
    walked = walked || out.walking;
    released = std::max(released, (out.effectors[left_].position - out.effectors[left_].commanded_target).norm());
    if (k == 1000)
      controller_->step(stale);
    if (k == 11000)
      input_.emergency_stop = true;
    if (k == 11100)
      input_.emergency_stop = false;
  }
  sca_test::stopCountingAllocations();
  EXPECT_EQ(sca_test::g_allocations.load(), 0);
  EXPECT_TRUE(walked);
  EXPECT_GT(released, 0.05) << "the release was not reached";
#endif
}

// ---------------------------------------------------------------------------------------------
// A nodelet's ~control_rate replaces the YAML's, and the entries that depend on the rate are
// validated against the new one.
TEST(MotionControlConfigTest, ControlRateOverrideIsValidatedWithTheRest)
{
  const Humanoid h = loadHumanoid();
  const YAML::Node node = h.yaml["motion_control"];
  EXPECT_EQ(parseMotionControlConfig(node, *h.model, "motion_control").control_rate,
            node["control_rate"].as<double>());
  EXPECT_EQ(parseMotionControlConfig(node, *h.model, "motion_control", 500.0).control_rate, 500.0);
  const double gain = node["trajectory"]["tracking_gain"].as<double>();
  try
  {
    parseMotionControlConfig(node, *h.model, "motion_control", 0.5 * gain);
    ADD_FAILURE() << "a control rate below trajectory.tracking_gain was accepted";
  }
  catch (const ConfigError& e)
  {
    EXPECT_NE(std::string(e.what()).find("tracking_gain: must be < control_rate"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
TEST(MotionControlConfigTest, ErrorsNameTheEntry)
{
  const Humanoid h = loadHumanoid();
  auto message = [&](const std::function<void(YAML::Node&)>& edit) -> std::string {
    YAML::Node node = YAML::Clone(h.yaml["motion_control"]);
    edit(node);
    try
    {
      parseMotionControlConfig(node, *h.model, "motion_control");
    }
    catch (const ConfigError& e)
    {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(message([](YAML::Node& n) { n["trajectory"]["time_constant"] = -1.0; })
                .find("motion_control.trajectory.time_constant: must be > 0"),
            std::string::npos);
  EXPECT_NE(message([](YAML::Node& n) { n.remove("damping"); }).find("motion_control.damping: missing"),
            std::string::npos);
  EXPECT_NE(message([](YAML::Node& n) { n["ik_weights"]["no_such_joint"] = 1.0; })
                .find("motion_control.ik_weights.no_such_joint: unknown DOF"),
            std::string::npos);
  EXPECT_NE(message([](YAML::Node& n) { n["ik_weights"]["l_elbow"] = 0.0; }).find("motion_control.ik_weights.l_elbow"),
            std::string::npos);
  EXPECT_NE(message([](YAML::Node& n) { n["walking"]["dofs"]["x"] = "l_elbow"; })
                .find("motion_control.walking.dofs.x: 'l_elbow' must be a prismatic joint"),
            std::string::npos);
  EXPECT_NE(message([](YAML::Node& n) { n["walking"]["enabled"] = "perhaps"; })
                .find("motion_control.walking.enabled"),
            std::string::npos);
  EXPECT_NE(message([](YAML::Node& n) { n["trajectory"]["tracking_gain"] = 2000.0; })
                .find("motion_control.trajectory.tracking_gain: must be < control_rate"),
            std::string::npos);
  EXPECT_NE(message([](YAML::Node& n) { n["command_lead"] = -1.0; }).find("motion_control.command_lead: must be >= 0"),
            std::string::npos);
  EXPECT_NE(message([](YAML::Node& n) { n.remove("command_lead"); }).find("motion_control.command_lead: missing"),
            std::string::npos);
  EXPECT_NE(message([](YAML::Node& n) { n["joint_limit_avoidance"]["border"] = 0.5; })
                .find("motion_control.joint_limit_avoidance.border: must be < 0.5"),
            std::string::npos);
  EXPECT_NE(message([](YAML::Node& n) { n["joint_limit_avoidance"]["weight"] = -1.0; })
                .find("motion_control.joint_limit_avoidance.weight: must be >= 0"),
            std::string::npos);
  EXPECT_NE(message([](YAML::Node& n) { n["joint_limit_avoidance"].remove("border"); })
                .find("motion_control.joint_limit_avoidance.border: missing"),
            std::string::npos);
  EXPECT_NE(message([](YAML::Node& n) { n.remove("joint_limit_avoidance"); })
                .find("motion_control.joint_limit_avoidance: missing"),
            std::string::npos);
  EXPECT_NE(message([](YAML::Node& n) { n["joint_limit_avoidance"]["weight"] = 300.0; })
                .find("motion_control.joint_limit_avoidance: nullspace_gain * (max joint_center_weights + weight)"),
            std::string::npos);
  EXPECT_EQ(message([](YAML::Node& n) {
              n["joint_limit_avoidance"]["border"] = 0.0;
              n["joint_limit_avoidance"]["weight"] = 300.0;
            }),
            "no error")
      << "border 0 turns the term off: its weight cannot destabilise anything";
  EXPECT_THROW(parseMotionControlConfig(YAML::Node(), *h.model, "motion_control"), ConfigError);
}

}  // namespace
}  // namespace self_collision_avoidance

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

// Collision avoidance core (paper Section III.B-C, eqs. 5-10) on the shipped humanoid:
// eq. 5 at the yellow-zone boundary, the sign of eq. 9 against FCL distances, the sign of
// eq. 10 against the cost function H of eq. 4, the filters, the red-zone stop and its reset,
// the `enabled` switch, the `all` option, the YAML errors and the absence of allocation.
#include "allocation_counter.h"
#include <self_collision_avoidance/simulation/closed_loop.h>
#include <self_collision_avoidance/collision_avoidance.h>
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/motion_control.h>
#include <self_collision_avoidance/robot_config.h>
#include <self_collision_avoidance/self_distance.h>

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <functional>
#include <random>
#include <string>
#include <vector>


namespace sca = self_collision_avoidance;

namespace
{
const std::string kUrdf = std::string(SCA_SOURCE_DIR) + "/urdf/humanoid.urdf";
const std::string kYaml = std::string(SCA_SOURCE_DIR) + "/config/humanoid.yaml";

class AvoidanceTest : public ::testing::Test
{
protected:
  AvoidanceTest()
    : model(sca::KinematicModel::fromUrdfFile(kUrdf))
    , yaml(sca::loadYamlFile(kYaml))
    , robot(sca::parseRobotConfig(yaml, model))
    , params(sca::parseCollisionAvoidanceParams(yaml, model, robot))
    , distance(model, robot.capsules, robot.zones)
    , state(model.makeState())
    , result(distance.makeResult())
    , targets(robot.effectors.size())
  {
  }

  int dof(const std::string& name) const
  {
    const int i = model.dofIndex(name);
    EXPECT_GE(i, 0) << name;
    return i;
  }
  int link(const std::string& name) const
  {
    const int i = model.linkIndex(name);
    EXPECT_GE(i, 0) << name;
    return i;
  }
  int effector(const std::string& name) const
  {
    for (std::size_t e = 0; e < robot.effectors.size(); ++e)
      if (robot.effectors[e].name == name)
        return static_cast<int>(e);
    ADD_FAILURE() << "no effector " << name;
    return 0;
  }

  // FK + self distance at q.
  void evaluate(const Eigen::VectorXd& q)
  {
    model.forwardKinematics(q, state);
    distance.compute(state, result);
  }

  // Random postures of the arms, head and upper body (fixed seed), clamped into the limits;
  // keeps those whose smallest pair is inside the yellow zone but outside the red zone.
  std::vector<Eigen::VectorXd> yellowPostures(int wanted, int max_tries = 20000)
  {
    std::mt19937 rng(20060601);
    std::vector<Eigen::VectorXd> found;
    const Eigen::VectorXd lower = model.lowerLimits();
    const Eigen::VectorXd upper = model.upperLimits();
    for (int attempt = 0; attempt < max_tries && static_cast<int>(found.size()) < wanted; ++attempt)
    {
      Eigen::VectorXd q = robot.rest_posture;
      for (int i = 0; i < model.dofCount(); ++i)
      {
        const std::string& name = model.dofs()[i].name;
        if (name.rfind("walk_", 0) == 0 || name.rfind("body_", 0) == 0)
          continue;
        const double lo = std::isfinite(lower[i]) ? lower[i] : -M_PI;
        const double hi = std::isfinite(upper[i]) ? upper[i] : M_PI;
        q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
      }
      evaluate(q);
      const double d = result.minimum.distance;
      if (d > robot.zones.red_zone + 0.002 && d < robot.zones.yellow_zone - 0.002)
        found.push_back(q);
    }
    return found;
  }

  // A synthetic smallest pair: l_hand (B) against torso (A) at `d` along `normal`, closest
  // points at the wrist and d behind it.
  void syntheticPair(double d, const Eigen::Vector3d& normal)
  {
    result.pairs.clear();
    sca::PairDistance pair;
    pair.pair = 0;
    pair.link_a = link("torso");
    pair.link_b = link("l_hand");
    pair.normal = normal.normalized();
    pair.point_b = state.link_poses[link("l_wrist")].translation();
    pair.point_a = pair.point_b - std::max(d, 0.0) * pair.normal;
    pair.distance = d;
    pair.layer = sca::Layer::Fine;
    result.pairs.push_back(pair);
    result.minimum = pair;
    result.zone = robot.zones.classify(d);
  }

  // One step of a fresh avoidance without the interval filter at the evaluated posture, every
  // target at its effector (no pull: the displacement is eq. 10's alone).
  sca::AvoidanceOutput unfilteredStepAtTheEffectors()
  {
    sca::CollisionAvoidanceParams unfiltered = params;
    unfiltered.interval_time_constant = 0.0;
    sca::CollisionAvoidance avoidance(model, robot, unfiltered);
    sca::AvoidanceOutput out = avoidance.makeOutput();
    for (std::size_t e = 0; e < targets.size(); ++e)
    {
      targets[e].active = true;
      targets[e].position = state.link_poses[robot.effectors[e].link_index].translation();
    }
    avoidance.step(state, result, targets, dt, out);
    return out;
  }

  double costH(const Eigen::VectorXd& q, const Eigen::VectorXd& center) const
  {
    const Eigen::VectorXd e = q - center;
    return 0.5 * e.dot(params.cost_weights.cwiseProduct(e));  // eq. 4
  }

  sca::KinematicModel model;
  YAML::Node yaml;
  sca::RobotConfig robot;
  sca::CollisionAvoidanceParams params;
  sca::SelfDistanceCalculator distance;
  sca::KinematicState state;
  sca::SelfDistanceResult result;
  std::vector<sca::EffectorTarget> targets;
  const double dt = 0.001;
};

// ---------------------------------------------------------------------------------------------
// Eq. 5: |dx| = d_yz - |p| along p inside the yellow zone, zero at and beyond d_yz, bounded at
// contact.
TEST_F(AvoidanceTest, Eq5AtTheYellowZoneBoundary)
{
  evaluate(robot.rest_posture);
  const double d_yz = params.zones.yellow_zone;
  const Eigen::Vector3d n = Eigen::Vector3d(0.3, 1.0, -0.2).normalized();
  struct Case
  {
    double d;
    double expected;  // |dx|
  };
  const Case cases[] = {{d_yz, 0.0}, {d_yz / 2.0, d_yz / 2.0}, {d_yz + 1e-6, 0.0},
                        {d_yz - 1e-6, 1e-6}, {0.0, d_yz}, {-0.01, d_yz}};
  for (const Case& c : cases)
  {
    sca::CollisionAvoidance avoidance(model, robot, params);
    sca::AvoidanceOutput out = avoidance.makeOutput();
    syntheticPair(c.d, n);
    avoidance.step(state, result, targets, dt, out);
    SCOPED_TRACE("d = " + std::to_string(c.d));
    if (c.d < params.zones.red_zone)
    {
      // Contact: the stop comes first; the force is what a forced reset recovers with.
      EXPECT_TRUE(out.emergency_stop);
      std::string message;
      ASSERT_TRUE(avoidance.resetEmergencyStop(true, "eq. 5 at contact", message));
      avoidance.step(state, result, targets, dt, out);
      EXPECT_EQ(out.mode, sca::AvoidanceMode::Recovery);
    }
    EXPECT_NEAR(out.delta_x.norm(), c.expected, 1e-12);
    if (c.d > 0.0 && c.d < d_yz)
    {
      // The printed form (d_yz / |p| - 1) p.
      const Eigen::Vector3d p = result.minimum.p();
      EXPECT_LT((out.delta_x - (d_yz / p.norm() - 1.0) * p).norm(), 1e-12);
    }
    if (c.expected > 0.0)
    {
      EXPECT_GT(out.delta_x.dot(n), 0.0);  // along p: pushes B away from A
      EXPECT_LT((out.virtual_force - params.spring_constant * out.delta_x).norm(), 1e-12);  // eq. 6
      EXPECT_EQ(out.pushing_pairs, 1);
    }
    else
    {
      EXPECT_EQ(out.pushing_pairs, 0);
      EXPECT_EQ(out.delta_q_norm, 0.0);
    }
    EXPECT_TRUE(out.delta_x.allFinite());
    EXPECT_TRUE(out.joint_center.allFinite());
  }
}

// Eq. 9 opens the gap: p^T J_p dq > 0, and the FCL distance of the same posture moved along dq
// grows by about the first-order prediction.
TEST_F(AvoidanceTest, Eq9JointShiftOpensTheGap)
{
  const std::vector<Eigen::VectorXd> postures = yellowPostures(40);
  ASSERT_GE(postures.size(), 20u) << "not enough random postures inside the yellow zone";
  Eigen::MatrixXd ja(3, model.dofCount()), jb(3, model.dofCount());
  // The force of the smallest pair alone (the paper's rule), so that dq is that pair's eq. 9
  // (the sum over pairs, `pairs: all`, is AllPairsAddUp's).
  sca::CollisionAvoidanceParams smallest = params;
  smallest.pairs = sca::PairSelection::Smallest;
  int checked = 0;
  for (const Eigen::VectorXd& q : postures)
  {
    evaluate(q);
    const sca::PairDistance pair = result.minimum;
    sca::CollisionAvoidance avoidance(model, robot, smallest);
    sca::AvoidanceOutput out = avoidance.makeOutput();
    avoidance.step(state, result, targets, dt, out);
    ASSERT_EQ(out.pushing_pairs, 1);
    // J_p from the kinematics, independently of the avoidance.
    model.pointJacobian(state, pair.link_b, pair.point_b, jb);
    model.pointJacobian(state, pair.link_a, pair.point_a, ja);
    const double opening_rate = pair.p().dot((jb - ja) * out.delta_q);
    EXPECT_GT(opening_rate, 0.0) << model.linkName(pair.link_a) << " - " << model.linkName(pair.link_b);
    // Against FCL: a small step along dq increases the distance.
    const double step = 1e-4 / out.delta_q.cwiseAbs().maxCoeff();
    const double predicted = step * pair.normal.dot((jb - ja) * out.delta_q);
    evaluate(q + step * out.delta_q);
    const double measured = result.minimum.distance - pair.distance;
    EXPECT_GT(measured, 0.0) << model.linkName(pair.link_a) << " - " << model.linkName(pair.link_b);
    if (result.minimum.link_a == pair.link_a && result.minimum.link_b == pair.link_b)
    {
      EXPECT_NEAR(measured, predicted, 0.2 * predicted + 1e-9);
      ++checked;
    }
  }
  EXPECT_GE(checked, 10);
}

// Locked DOFs (walking) are never moved by the joint center.
TEST_F(AvoidanceTest, LockedJointsStayAtRest)
{
  const std::vector<Eigen::VectorXd> postures = yellowPostures(10);
  ASSERT_FALSE(postures.empty());
  int locked = 0;
  for (int i = 0; i < model.dofCount(); ++i)
    locked += params.locked[i] ? 1 : 0;
  ASSERT_GT(locked, 0) << "the shipped config locks the walking DOFs";
  for (const Eigen::VectorXd& q : postures)
  {
    evaluate(q);
    sca::CollisionAvoidance avoidance(model, robot, params);
    sca::AvoidanceOutput out = avoidance.makeOutput();
    avoidance.step(state, result, targets, dt, out);
    for (int i = 0; i < model.dofCount(); ++i)
      if (params.locked[i])
      {
        EXPECT_EQ(out.delta_q[i], 0.0) << model.dofs()[i].name;
        EXPECT_EQ(out.joint_center[i], q[i]) << model.dofs()[i].name;
      }
  }
}

// Eq. 10: the displacement lowers H (eq. 4, around the center q + dq): H(q + J# dx) < H(q),
// and the opposite displacement raises it.
TEST_F(AvoidanceTest, Eq10DisplacementLowersTheCost)
{
  const std::vector<Eigen::VectorXd> postures = yellowPostures(30);
  ASSERT_GE(postures.size(), 10u);
  const int n = model.dofCount();
  Eigen::MatrixXd j(3, n);
  int checked = 0;
  for (const Eigen::VectorXd& q : postures)
  {
    evaluate(q);
    const sca::AvoidanceOutput out = unfilteredStepAtTheEffectors();
    const Eigen::VectorXd center = q + out.delta_q;  // the unclamped center H is taken around
    for (std::size_t e = 0; e < targets.size(); ++e)
    {
      const Eigen::Vector3d dx = out.intervals[e].displacement;
      if (dx.norm() < 1e-9 || dx.cwiseAbs().maxCoeff() >= params.max_displacement)
        continue;  // this effector's chain is not involved, or the cap changed the direction
      // The motion control's J# (its own class): damped, metric W_ik^-1, the columns of the
      // locked (walking) DOFs zero as in its IK when not walking.
      const int l = robot.effectors[e].link_index;
      model.pointJacobian(state, l, state.link_poses[l].translation(), j);
      for (int i = 0; i < n; ++i)
        if (params.locked[i])
          j.col(i).setZero();
      sca::WeightedPseudoInverse solver(3, n);
      solver.compute(j, params.ik_weights.cwiseInverse(), params.damping);
      const Eigen::MatrixXd pinv = solver.pinv();
      const double h0 = costH(q, center);
      const double down = costH(q + pinv * dx, center);
      const double up = costH(q - pinv * dx, center);
      EXPECT_LT(down, h0) << robot.effectors[e].name;
      EXPECT_GT(up, down) << robot.effectors[e].name;
      // The displacement points where the joint center moves the effector: (J dq) . dx > 0.
      EXPECT_GT((j * out.delta_q).dot(dx), 0.0) << robot.effectors[e].name;
      // The box spans from the target to the displacement (Fig. 3).
      EXPECT_LT((out.intervals[e].lower - dx.cwiseMin(0.0)).norm(), 1e-12);
      EXPECT_LT((out.intervals[e].upper - dx.cwiseMax(0.0)).norm(), 1e-12);
      EXPECT_LT((out.commanded_targets[e] - (targets[e].position + dx)).norm(), 1e-12);
      ++checked;
    }
  }
  EXPECT_GE(checked, 10);
}

// Eq. 10's J# is the motion control's, which locks a DOF at its joint limit: a DOF at a limit
// has no share in the displacement, which is then computed as if its column of J were zero.
// Otherwise the displacement would count on a motion the arm cannot make, and the IK would
// realize it with the other joints, another motion of the arm.
TEST_F(AvoidanceTest, Eq10LeavesTheDofsAtAJointLimitOutOfItsInverse)
{
  const std::vector<Eigen::VectorXd> postures = yellowPostures(30);
  ASSERT_GE(postures.size(), 10u);
  const int n = model.dofCount();
  const Eigen::VectorXd lower = model.lowerLimits();
  const Eigen::VectorXd upper = model.upperLimits();
  Eigen::MatrixXd j(3, n);
  int checked = 0, differs = 0;
  for (const Eigen::VectorXd& start : postures)
    for (int i = 0; i < n; ++i)
    {
      if (params.locked[i] || !std::isfinite(lower[i]) || !std::isfinite(upper[i]))
        continue;
      Eigen::VectorXd q = start;
      q[i] = q[i] - lower[i] < upper[i] - q[i] ? lower[i] : upper[i];
      evaluate(q);
      if (result.minimum.distance <= robot.zones.red_zone || result.minimum.distance >= robot.zones.yellow_zone)
        continue;
      const sca::AvoidanceOutput out = unfilteredStepAtTheEffectors();
      for (std::size_t e = 0; e < targets.size(); ++e)
      {
        const Eigen::Vector3d dx = out.intervals[e].displacement;
        const int l = robot.effectors[e].link_index;
        model.pointJacobian(state, l, state.link_poses[l].translation(), j);
        if (dx.norm() < 1e-6 || dx.cwiseAbs().maxCoeff() >= params.max_displacement || j.col(i).norm() < 1e-3)
          continue;  // not this effector's DOF, no displacement, or the cap changed it
        for (int k = 0; k < n; ++k)
          if (params.locked[k])
            j.col(k).setZero();
        // x_disp = alpha J#^T W dq (eq. 10), J# = pinv: with and without DOF i's column.
        const auto reference = [&](bool without_i) {
          Eigen::MatrixXd jj = j;
          if (without_i)
            jj.col(i).setZero();
          sca::WeightedPseudoInverse solver(3, n);
          solver.compute(jj, params.ik_weights.cwiseInverse(), params.damping);
          const Eigen::Vector3d x =
              params.step_width * solver.pinv().transpose() * params.cost_weights.cwiseProduct(out.delta_q);
          return x;
        };
        const Eigen::Vector3d without = reference(true), with = reference(false);
        EXPECT_LT((dx - without).norm(), 1e-9 * std::max(1.0, without.norm()))
            << robot.effectors[e].name << ", " << model.dofs()[i].name << " at its limit";
        differs += (with - without).norm() > 1e-6 ? 1 : 0;
        ++checked;
      }
    }
  std::printf("eq. 10 with a DOF at its limit: %d displacements checked, %d depend on that DOF\n", checked, differs);
  EXPECT_GE(checked, 10);
  EXPECT_GE(differs, 10) << "the check must see DOFs whose column matters";
}

// The filters bound the change per cycle by the first-order gain 1 - exp(-dt / tau), also when
// the pushing pair flips its direction every cycle (the pair switch of Fig. 6, t3); after the
// yellow zone is left the interval decays (it does not drop to zero at once) and the joint center
// goes back to the rest posture.
TEST_F(AvoidanceTest, FiltersBoundThePerCycleChange)
{
  evaluate(robot.rest_posture);
  sca::CollisionAvoidance avoidance(model, robot, params);
  sca::CollisionAvoidanceParams raw_params = params;
  raw_params.joint_center_time_constant = 0.0;
  raw_params.interval_time_constant = 0.0;
  sca::CollisionAvoidance raw(model, robot, raw_params);
  sca::AvoidanceOutput out = avoidance.makeOutput(), raw_out = raw.makeOutput();
  const int e = effector("left_arm");
  targets[e].active = true;
  targets[e].position = state.link_poses[robot.effectors[e].link_index].translation();
  const double center_gain = -std::expm1(-dt / params.joint_center_time_constant);
  const double interval_gain = -std::expm1(-dt / params.interval_time_constant);
  ASSERT_GT(center_gain, 0.0);
  ASSERT_LT(center_gain, 0.5);
  ASSERT_LT(interval_gain, 0.5);

  // First cycle outside the yellow zone: center at rest.
  syntheticPair(params.zones.yellow_zone + 0.01, Eigen::Vector3d::UnitY());
  avoidance.step(state, result, targets, dt, out);
  Eigen::VectorXd previous_center = out.joint_center;
  sca::TaskInterval previous = out.intervals[e];
  double largest_center_step = 0.0;
  for (int cycle = 0; cycle < 200; ++cycle)
  {
    const Eigen::Vector3d normal = (cycle % 2 == 0) ? Eigen::Vector3d(0.2, 1.0, 0.1)
                                                    : Eigen::Vector3d(0.1, -0.3, 1.0);
    syntheticPair(0.01, normal);
    avoidance.step(state, result, targets, dt, out);
    raw.step(state, result, targets, dt, raw_out);
    const Eigen::VectorXd raw_center = raw_out.joint_center;
    EXPECT_LE((out.joint_center - previous_center).cwiseAbs().maxCoeff(),
              center_gain * (raw_center - previous_center).cwiseAbs().maxCoeff() + 1e-12);
    largest_center_step = std::max(largest_center_step,
                                   (out.joint_center - previous_center).cwiseAbs().maxCoeff());
    const Eigen::Vector3d raw_disp = raw_out.intervals[e].displacement;
    EXPECT_LE((out.intervals[e].displacement - previous.displacement).cwiseAbs().maxCoeff(),
              interval_gain * (raw_disp - previous.displacement).cwiseAbs().maxCoeff() + 1e-12);
    // The box is the one the filtered displacement spans (Fig. 3).
    EXPECT_EQ(out.intervals[e].lower, out.intervals[e].displacement.cwiseMin(0.0));
    EXPECT_EQ(out.intervals[e].upper, out.intervals[e].displacement.cwiseMax(0.0));
    previous_center = out.joint_center;
    previous = out.intervals[e];
  }
  EXPECT_GT(largest_center_step, 0.0);
  ASSERT_GT(out.intervals[e].displacement.norm(), 1e-4) << "the synthetic pair moves the left arm";

  // Leave the yellow zone: the displacement decays as exp(-t / tau), the box with it.
  const sca::TaskInterval at_exit = out.intervals[e];
  syntheticPair(params.zones.yellow_zone + 0.01, Eigen::Vector3d::UnitY());
  const int cycles = 10;
  for (int cycle = 0; cycle < cycles; ++cycle)
    avoidance.step(state, result, targets, dt, out);
  const double decay = std::exp(-cycles * dt / params.interval_time_constant);
  EXPECT_LT((out.intervals[e].displacement - decay * at_exit.displacement).norm(),
            1e-9 + 1e-9 * at_exit.displacement.norm());
  EXPECT_GT(out.intervals[e].displacement.norm(), 0.1 * at_exit.displacement.norm());
  for (int cycle = 0; cycle < 20000; ++cycle)
    avoidance.step(state, result, targets, dt, out);
  EXPECT_LT(out.intervals[e].displacement.norm(), 1e-9);
  EXPECT_LT((out.intervals[e].upper - out.intervals[e].lower).norm(), 1e-9);
  EXPECT_LT((out.joint_center - robot.rest_posture).cwiseAbs().maxCoeff(), 1e-9);
}

// The joint center is inside the joint limits whatever the force.
TEST_F(AvoidanceTest, JointCenterInsideLimits)
{
  const Eigen::VectorXd lower = model.lowerLimits(), upper = model.upperLimits();
  sca::CollisionAvoidanceParams strong = params;
  strong.compliance_scale = 1e-6;  // a huge shift
  strong.joint_center_time_constant = 0.0;
  for (const Eigen::VectorXd& q : yellowPostures(10))
  {
    evaluate(q);
    sca::CollisionAvoidance avoidance(model, robot, strong);
    sca::AvoidanceOutput out = avoidance.makeOutput();
    avoidance.step(state, result, targets, dt, out);
    EXPECT_TRUE((out.joint_center.array() >= lower.array()).all());
    EXPECT_TRUE((out.joint_center.array() <= upper.array()).all());
  }
}

// Red zone: the stop latches in the same cycle and holds the outputs; a plain reset is refused
// while inside the red zone; a forced one enters recovery (targets ignored) which ends once the
// yellow zone is left.
TEST_F(AvoidanceTest, RedZoneStopResetAndRecovery)
{
  evaluate(robot.rest_posture);
  sca::CollisionAvoidance avoidance(model, robot, params);
  sca::AvoidanceOutput out = avoidance.makeOutput();
  const int e = effector("left_arm");
  targets[e].active = true;
  targets[e].position = Eigen::Vector3d(0.3, 0.2, 0.8);
  syntheticPair(0.02, Eigen::Vector3d::UnitY());
  for (int i = 0; i < 50; ++i)
    avoidance.step(state, result, targets, dt, out);
  EXPECT_FALSE(out.emergency_stop);
  EXPECT_EQ(out.mode, sca::AvoidanceMode::Normal);
  EXPECT_TRUE(out.reason.empty());
  const Eigen::VectorXd center_before = out.joint_center;

  syntheticPair(0.5 * params.zones.red_zone, Eigen::Vector3d::UnitY());
  avoidance.step(state, result, targets, dt, out);
  EXPECT_TRUE(out.emergency_stop);  // same cycle
  EXPECT_EQ(out.mode, sca::AvoidanceMode::Stopped);
  EXPECT_NE(out.reason.find("red zone"), std::string::npos) << out.reason;
  EXPECT_NE(out.reason.find("l_hand"), std::string::npos) << out.reason;
  EXPECT_EQ(avoidance.stopReason(), out.reason);
  EXPECT_EQ(out.joint_center, center_before);  // held

  // Latched: out of the red zone, still stopped.
  syntheticPair(0.02, Eigen::Vector3d::UnitY());
  avoidance.step(state, result, targets, dt, out);
  EXPECT_TRUE(out.emergency_stop);
  syntheticPair(0.5 * params.zones.red_zone, Eigen::Vector3d::UnitY());
  avoidance.step(state, result, targets, dt, out);

  std::string message;
  EXPECT_FALSE(avoidance.resetEmergencyStop(false, "test", message));
  EXPECT_NE(message.find("red zone"), std::string::npos) << message;
  avoidance.step(state, result, targets, dt, out);
  EXPECT_TRUE(out.emergency_stop);

  EXPECT_TRUE(avoidance.resetEmergencyStop(true, "test", message)) << message;
  avoidance.step(state, result, targets, dt, out);
  EXPECT_FALSE(out.emergency_stop);  // still inside the red zone but not worse: no re-latch
  EXPECT_EQ(out.mode, sca::AvoidanceMode::Recovery);
  EXPECT_FALSE(out.interval_active[e]);  // targets ignored
  EXPECT_GT(out.delta_q_norm, 0.0);       // the force pushes out
  EXPECT_TRUE(out.reason.empty());

  // Getting worse during the recovery latches again.
  syntheticPair(0.5 * params.zones.red_zone - params.recovery_tolerance - 1e-4,
                Eigen::Vector3d::UnitY());
  avoidance.step(state, result, targets, dt, out);
  EXPECT_TRUE(out.emergency_stop);
  EXPECT_TRUE(avoidance.resetEmergencyStop(true, "test again", message)) << message;

  // Out of the red zone, still in the yellow zone: recovery goes on.
  syntheticPair(0.02, Eigen::Vector3d::UnitY());
  avoidance.step(state, result, targets, dt, out);
  EXPECT_EQ(out.mode, sca::AvoidanceMode::Recovery);
  EXPECT_FALSE(out.interval_active[e]);
  // Out of the yellow zone: normal, targets active again.
  syntheticPair(params.zones.yellow_zone + 0.001, Eigen::Vector3d::UnitY());
  avoidance.step(state, result, targets, dt, out);
  EXPECT_EQ(out.mode, sca::AvoidanceMode::Normal);
  EXPECT_TRUE(out.interval_active[e]);
  // In normal mode the red zone stops again.
  syntheticPair(0.5 * params.zones.red_zone, Eigen::Vector3d::UnitY());
  avoidance.step(state, result, targets, dt, out);
  EXPECT_TRUE(out.emergency_stop);
}

// A plain reset outside the red zone is accepted; inside the yellow zone it recovers first.
TEST_F(AvoidanceTest, PlainResetOutsideTheRedZone)
{
  evaluate(robot.rest_posture);
  sca::CollisionAvoidance avoidance(model, robot, params);
  sca::AvoidanceOutput out = avoidance.makeOutput();
  std::string message;
  EXPECT_TRUE(avoidance.resetEmergencyStop(false, "", message));  // not stopped: no-op
  syntheticPair(0.0, Eigen::Vector3d::UnitZ());
  avoidance.step(state, result, targets, dt, out);
  ASSERT_TRUE(out.emergency_stop);
  syntheticPair(0.03, Eigen::Vector3d::UnitZ());
  avoidance.step(state, result, targets, dt, out);
  EXPECT_TRUE(avoidance.resetEmergencyStop(false, "operator", message)) << message;
  avoidance.step(state, result, targets, dt, out);
  EXPECT_FALSE(out.emergency_stop);
  EXPECT_EQ(out.mode, sca::AvoidanceMode::Recovery);
  syntheticPair(0.001, Eigen::Vector3d::UnitZ());  // red again: this reset was not inside it
  avoidance.step(state, result, targets, dt, out);
  EXPECT_TRUE(out.emergency_stop);
}

// A stop latched before a restart: a new instance restored from the recorded reason
// starts stopped (outputs held, outside the red zone too) until reset; the recorded reason does
// not pile up over restarts.
TEST_F(AvoidanceTest, RestoredStopLatchesUntilReset)
{
  evaluate(robot.rest_posture);
  std::string recorded;
  {
    sca::CollisionAvoidance before(model, robot, params);
    sca::AvoidanceOutput out = before.makeOutput();
    EXPECT_TRUE(before.persistentStopReason().empty());
    syntheticPair(0.5 * params.zones.red_zone, Eigen::Vector3d::UnitY());
    before.step(state, result, targets, dt, out);
    ASSERT_TRUE(out.emergency_stop);
    recorded = before.persistentStopReason();
    EXPECT_EQ(recorded, before.stopReason());
  }
  sca::CollisionAvoidance after(model, robot, params);
  sca::AvoidanceOutput out = after.makeOutput();
  const Eigen::VectorXd center_before = out.joint_center;
  after.restoreEmergencyStop(recorded);
  EXPECT_TRUE(after.stopped());
  EXPECT_EQ(after.mode(), sca::AvoidanceMode::Stopped);
  EXPECT_NE(after.stopReason().find("restart"), std::string::npos) << after.stopReason();
  EXPECT_NE(after.stopReason().find(recorded), std::string::npos) << after.stopReason();
  EXPECT_EQ(after.persistentStopReason(), recorded);  // a second restart records the same
  // Far outside the red zone: still stopped, outputs held.
  syntheticPair(params.zones.yellow_zone + 0.01, Eigen::Vector3d::UnitY());
  for (int i = 0; i < 10; ++i)
    after.step(state, result, targets, dt, out);
  EXPECT_TRUE(out.emergency_stop);
  EXPECT_EQ(out.mode, sca::AvoidanceMode::Stopped);
  EXPECT_EQ(out.joint_center, center_before);
  std::string message;
  EXPECT_TRUE(after.resetEmergencyStop(false, "operator", message)) << message;
  EXPECT_TRUE(after.persistentStopReason().empty());
  after.step(state, result, targets, dt, out);
  EXPECT_FALSE(out.emergency_stop);
  EXPECT_EQ(out.mode, sca::AvoidanceMode::Normal);
}

// enabled: false (comparison experiments): no force, no interval; the zone is reported, and the
// red-zone stop stays in force: switching the avoidance off never switches the stop off.
TEST_F(AvoidanceTest, DisabledNeitherPushesNorShiftsButStillStops)
{
  evaluate(robot.rest_posture);
  sca::CollisionAvoidanceParams off = params;
  off.enabled = false;
  sca::CollisionAvoidance avoidance(model, robot, off);
  sca::AvoidanceOutput out = avoidance.makeOutput();
  const int e = effector("left_arm");
  targets[e].active = true;
  targets[e].position = Eigen::Vector3d(0.3, 0.2, 0.8);
  syntheticPair(0.02, Eigen::Vector3d::UnitY());  // yellow, not red
  for (int i = 0; i < 10; ++i)
    avoidance.step(state, result, targets, dt, out);
  EXPECT_FALSE(out.emergency_stop);
  EXPECT_EQ(out.mode, sca::AvoidanceMode::Disabled);
  EXPECT_EQ(out.zone, sca::Zone::Yellow);
  EXPECT_EQ(out.delta_q_norm, 0.0);
  EXPECT_EQ(out.intervals[e].displacement.norm(), 0.0);
  EXPECT_TRUE(out.interval_active[e]);
  EXPECT_LT((out.joint_center - robot.rest_posture).norm(), 1e-12);
  // The red zone stops, disabled or not, and the stop latches.
  syntheticPair(0.001, Eigen::Vector3d::UnitY());
  avoidance.step(state, result, targets, dt, out);
  EXPECT_TRUE(out.emergency_stop);
  EXPECT_EQ(out.mode, sca::AvoidanceMode::Stopped);
  syntheticPair(0.02, Eigen::Vector3d::UnitY());
  avoidance.step(state, result, targets, dt, out);
  EXPECT_TRUE(out.emergency_stop);
}

// red_zone_stop: false (a start-up entry, for the avoidance-off runs that count red-zone
// entries): the red zone is reported and nothing stops.
TEST_F(AvoidanceTest, RedZoneStopOffReportsWithoutStopping)
{
  evaluate(robot.rest_posture);
  sca::CollisionAvoidanceParams off = params;
  off.enabled = false;
  off.red_zone_stop = false;
  sca::CollisionAvoidance avoidance(model, robot, off);
  sca::AvoidanceOutput out = avoidance.makeOutput();
  syntheticPair(0.001, Eigen::Vector3d::UnitY());
  for (int i = 0; i < 10; ++i)
    avoidance.step(state, result, targets, dt, out);
  EXPECT_FALSE(out.emergency_stop);
  EXPECT_EQ(out.zone, sca::Zone::Red);
  EXPECT_EQ(out.mode, sca::AvoidanceMode::Disabled);
  // The YAML entry: optional, true when absent, a bool when present.
  EXPECT_TRUE(sca::parseCollisionAvoidanceParams(yaml, model, robot).red_zone_stop);
  YAML::Node edited = YAML::Clone(yaml);
  edited["collision_avoidance"]["red_zone_stop"] = false;
  EXPECT_FALSE(sca::parseCollisionAvoidanceParams(edited, model, robot).red_zone_stop);
  edited["collision_avoidance"]["red_zone_stop"] = "maybe";
  EXPECT_THROW(sca::parseCollisionAvoidanceParams(edited, model, robot), sca::ConfigError);
}

// `pairs: all` adds the forces of every pair inside the yellow zone; `smallest` takes one.
TEST_F(AvoidanceTest, AllPairsAddUp)
{
  evaluate(robot.rest_posture);
  syntheticPair(0.02, Eigen::Vector3d::UnitY());
  sca::PairDistance second = result.pairs[0];
  second.link_b = link("r_hand");
  second.point_b = state.link_poses[link("r_wrist")].translation();
  second.normal = -Eigen::Vector3d::UnitY();
  second.point_a = second.point_b - 0.03 * second.normal;
  second.distance = 0.03;
  sca::PairDistance far = second;
  far.distance = params.zones.yellow_zone + 0.01;  // inside the warning zone only
  result.pairs.push_back(second);
  result.pairs.push_back(far);

  sca::CollisionAvoidanceParams smallest = params, all = params;
  smallest.pairs = sca::PairSelection::Smallest;
  all.pairs = sca::PairSelection::All;
  sca::CollisionAvoidance smallest_avoidance(model, robot, smallest), all_avoidance(model, robot, all);
  sca::AvoidanceOutput smallest_out = smallest_avoidance.makeOutput(), all_out = all_avoidance.makeOutput();
  smallest_avoidance.step(state, result, targets, dt, smallest_out);
  all_avoidance.step(state, result, targets, dt, all_out);
  EXPECT_EQ(smallest_out.pushing_pairs, 1);
  EXPECT_EQ(all_out.pushing_pairs, 2);
  const Eigen::Vector3d expected_dx = 0.03 * Eigen::Vector3d::UnitY() - 0.02 * Eigen::Vector3d::UnitY();
  EXPECT_LT((all_out.delta_x - expected_dx).norm(), 1e-12);
  // The second pair moves the right arm, which the smallest pair does not.
  const int r_elbow = dof("r_elbow");
  EXPECT_EQ(smallest_out.delta_q[r_elbow], 0.0);
  EXPECT_NE(all_out.delta_q[r_elbow], 0.0);
}

// Bad input (NaN) holds the outputs, is never propagated, and asks the motion control to hold.
TEST_F(AvoidanceTest, NonFiniteInputHolds)
{
  evaluate(robot.rest_posture);
  sca::CollisionAvoidance avoidance(model, robot, params);
  sca::AvoidanceOutput out = avoidance.makeOutput();
  syntheticPair(0.02, Eigen::Vector3d::UnitY());
  avoidance.step(state, result, targets, dt, out);
  EXPECT_FALSE(out.hold);
  const Eigen::VectorXd center = out.joint_center;
  result.minimum.distance = std::nan("");
  avoidance.step(state, result, targets, dt, out);
  EXPECT_FALSE(out.input_valid);
  EXPECT_TRUE(out.hold);
  EXPECT_EQ(out.joint_center, center);
  syntheticPair(0.02, Eigen::Vector3d::UnitY());
  targets[0].active = true;
  targets[0].position = Eigen::Vector3d(std::nan(""), 0.0, 0.0);
  avoidance.step(state, result, targets, dt, out);
  EXPECT_FALSE(out.input_valid);
  EXPECT_TRUE(out.hold);
  EXPECT_TRUE(out.joint_center.allFinite());
  targets[0].active = false;
  avoidance.step(state, result, targets, dt, out);
  EXPECT_TRUE(out.input_valid);
  EXPECT_FALSE(out.hold);
}

// Every non-finite value a cycle reads, and every inconsistency, gives a hold naming the field,
// never the free zone and never motion: a NaN compares false with every zone boundary, so
// without the check a NaN distance would pass the red-zone test as "not red".
TEST_F(AvoidanceTest, EveryNonFiniteFieldHoldsAndNamesIt)
{
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  struct Case
  {
    const char* field;
    std::function<void()> spoil;
  };
  const std::vector<Case> cases = {
      {"self_distance.min_distance", [&] { result.minimum.distance = nan; }},
      {"self_distance.min_distance", [&] { result.minimum.distance = inf; }},
      {"self_distance.min_distance", [&] { result.minimum.distance = -inf; }},
      {"self_distance.min_distance", [&] { result.minimum.normal.x() = nan; }},
      {"self_distance.min_distance", [&] { result.minimum.point_b.z() = inf; }},
      {"self_distance.min_distance", [&] { result.minimum.link_a = model.linkCount(); }},
      {"self_distance.pairs[0]", [&] { result.pairs[0].distance = nan; }},
      {"self_distance.pairs[0]", [&] { result.pairs[0].normal.y() = inf; }},
      {"self_distance.pairs[0]", [&] { result.pairs[0].point_a.x() = nan; }},
      {"self_distance.pairs[0]", [&] { result.pairs[0].distance = 0.001; }},  // nearer than the minimum
      {"joint_state.position", [&] { state.q[0] = nan; }},
  };
  for (const Case& c : cases)
  {
    evaluate(robot.rest_posture);
    sca::CollisionAvoidance avoidance(model, robot, params);
    sca::AvoidanceOutput out = avoidance.makeOutput();
    const int e = effector("left_arm");
    targets[e].active = true;
    targets[e].position = state.link_poses[model.linkIndex("l_wrist")].translation();
    syntheticPair(0.02, Eigen::Vector3d::UnitY());
    avoidance.step(state, result, targets, dt, out);
    ASSERT_FALSE(out.hold) << c.field;
    const Eigen::VectorXd center = out.joint_center;
    const sca::TaskInterval interval = out.intervals[e];
    c.spoil();
    avoidance.step(state, result, targets, dt, out);
    EXPECT_TRUE(out.hold) << c.field;
    EXPECT_FALSE(out.input_valid) << c.field;
    EXPECT_NE(out.zone, sca::Zone::Free) << c.field;
    EXPECT_NE(out.reason.find(c.field), std::string::npos) << c.field << ": " << out.reason;
    EXPECT_EQ(out.joint_center, center) << c.field;
    EXPECT_EQ(out.intervals[e].displacement, interval.displacement) << c.field;
    EXPECT_FALSE(out.interval_active[e]) << c.field;
    EXPECT_TRUE(out.joint_center.allFinite()) << c.field;
  }
  // A result that names no pair (+inf, no links): valid only for a model without pairs; the
  // humanoid has pairs, so it is refused (a foreign publisher could keep the guard fresh).
  evaluate(robot.rest_posture);
  sca::CollisionAvoidance avoidance(model, robot, params);
  sca::AvoidanceOutput out = avoidance.makeOutput();
  result.pairs.clear();
  result.minimum = sca::PairDistance();
  avoidance.step(state, result, targets, dt, out);
  EXPECT_TRUE(out.hold);
  EXPECT_NE(out.zone, sca::Zone::Free);
  sca::RobotConfig no_pairs = robot;
  no_pairs.capsules.pairs.clear();
  sca::CollisionAvoidance unpaired(model, no_pairs, params);
  sca::AvoidanceOutput unpaired_out = unpaired.makeOutput();
  unpaired.step(state, result, targets, dt, unpaired_out);
  EXPECT_FALSE(unpaired_out.hold) << unpaired_out.reason;
  EXPECT_EQ(unpaired_out.zone, sca::Zone::Free);
}

// A latched stop stays latched through refused cycles.
TEST_F(AvoidanceTest, RefusedCycleKeepsTheStop)
{
  evaluate(robot.rest_posture);
  sca::CollisionAvoidance avoidance(model, robot, params);
  sca::AvoidanceOutput out = avoidance.makeOutput();
  syntheticPair(0.001, Eigen::Vector3d::UnitY());
  avoidance.step(state, result, targets, dt, out);
  ASSERT_TRUE(out.emergency_stop);
  result.minimum.distance = std::nan("");
  avoidance.step(state, result, targets, dt, out);
  EXPECT_TRUE(out.hold);
  EXPECT_TRUE(out.emergency_stop);
  avoidance.refuseCycle("self_distance refused: test", out);
  EXPECT_TRUE(out.emergency_stop);
  EXPECT_EQ(out.reason, "self_distance refused: test");
  EXPECT_TRUE(avoidance.stopped());
}

// One cycle allocates nothing (inside the yellow zone, both effectors with targets, a stop).
TEST_F(AvoidanceTest, StepDoesNotAllocate)
{
  if (!sca_test::allocationCountingAvailable())
    GTEST_SKIP() << "allocation counting is off under the address sanitizer";
  const std::vector<Eigen::VectorXd> postures = yellowPostures(1);
  ASSERT_FALSE(postures.empty());
  evaluate(postures[0]);
  for (auto& target : targets)
  {
    target.active = true;
    target.position = Eigen::Vector3d(0.25, 0.0, 0.8);
  }
  // The counter works: a vector allocates.
  sca_test::startCountingAllocations();
  std::vector<double>* probe = new std::vector<double>(100);
  Eigen::VectorXd probe_eigen(100);
  sca_test::stopCountingAllocations();
  delete probe;
  ASSERT_GE(sca_test::g_allocations.load(), 3);
  for (const auto selection : {sca::PairSelection::Smallest, sca::PairSelection::All})
  {
    sca::CollisionAvoidanceParams p = params;
    p.pairs = selection;
    sca::CollisionAvoidance avoidance(model, robot, p);
    sca::AvoidanceOutput out = avoidance.makeOutput();
    avoidance.step(state, result, targets, dt, out);  // warm-up
    sca_test::startCountingAllocations();
    for (int i = 0; i < 100; ++i)
      avoidance.step(state, result, targets, dt, out);
    const double d = result.minimum.distance;
    result.minimum.distance = 0.0;  // red zone: the stop and its reason string
    avoidance.step(state, result, targets, dt, out);
    result.minimum.distance = d;
    sca_test::stopCountingAllocations();
    EXPECT_TRUE(out.emergency_stop);
    EXPECT_EQ(sca_test::g_allocations.load(), 0);
  }
}

// Inside the yellow zone the target may pull the effector by at most approach_distance: in every
// direction (`all`) or against eq. 10's displacement only (`against`); in recovery the target is
// ignored.
// The activation band (beyond the paper): across the yellow zone's boundary the commanded target
// and the joint center change continuously (the paper's step makes both jump: the approach limit
// and q + dq switch on at once), and deeper than the band the avoidance acts as without it.
TEST_F(AvoidanceTest, ActivationBandMakesTheZoneBoundaryContinuous)
{
  const Eigen::VectorXd q = robot.rest_posture + 0.3 * (model.upperLimits() - robot.rest_posture).cwiseMin(1.0);
  evaluate(q);
  const int e = effector("left_arm");
  targets[e].active = true;
  targets[e].position = state.link_poses[robot.effectors[e].link_index].translation() + Eigen::Vector3d(0.3, -0.2, 0.0);
  const double d_yz = params.zones.yellow_zone;
  ASSERT_GT(params.activation_band, 0.0);
  // Commanded target and joint center of one unfiltered cycle at distance d.
  auto at = [&](double d, double band, Eigen::Vector3d& commanded, Eigen::VectorXd& center) {
    sca::CollisionAvoidanceParams p = params;
    p.interval_time_constant = 0.0;
    p.joint_center_time_constant = 0.0;
    p.activation_band = band;
    sca::CollisionAvoidance avoidance(model, robot, p);
    sca::AvoidanceOutput out = avoidance.makeOutput();
    syntheticPair(d, Eigen::Vector3d(0.2, 1.0, 0.1));
    avoidance.step(state, result, targets, dt, out);
    commanded = out.commanded_targets[e];
    center = out.joint_center;
  };
  Eigen::Vector3d c_out, c_in, c_deep, c_deep_paper, c_out_paper, c_in_paper;
  Eigen::VectorXd j_out, j_in, j_deep, j_deep_paper, j_out_paper, j_in_paper;
  const double eps = 1e-6;
  at(d_yz + eps, params.activation_band, c_out, j_out);
  at(d_yz - eps, params.activation_band, c_in, j_in);
  at(d_yz + eps, 0.0, c_out_paper, j_out_paper);
  at(d_yz - eps, 0.0, c_in_paper, j_in_paper);
  std::printf("[ activation band ] commanded target step at the boundary: %.3g m with the band, %.3g m without; "
              "joint center step %.3g / %.3g rad\n",
              (c_in - c_out).norm(), (c_in_paper - c_out_paper).norm(), (j_in - j_out).cwiseAbs().maxCoeff(),
              (j_in_paper - j_out_paper).cwiseAbs().maxCoeff());
  EXPECT_LT((c_in - c_out).norm(), 1e-4);
  EXPECT_LT((j_in - j_out).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_GT((c_in_paper - c_out_paper).norm(), 0.1);  // the step the band removes
  EXPECT_GT((j_in_paper - j_out_paper).cwiseAbs().maxCoeff(), 0.1);
  // Deeper than the band: the same as the paper's step.
  const double deep = d_yz - params.activation_band - 0.001;
  at(deep, params.activation_band, c_deep, j_deep);
  at(deep, 0.0, c_deep_paper, j_deep_paper);
  EXPECT_LT((c_deep - c_deep_paper).norm(), 1e-12);
  EXPECT_LT((j_deep - j_deep_paper).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(AvoidanceTest, ApproachDistanceAndRecoveryBoundTheCommandedTarget)
{
  const std::vector<Eigen::VectorXd> postures = yellowPostures(10);
  ASSERT_FALSE(postures.empty());
  ASSERT_EQ(params.approach_limit, sca::ApproachLimit::Separate);  // the shipped default
  for (const sca::ApproachLimit mode :
       {sca::ApproachLimit::All, sca::ApproachLimit::Against, sca::ApproachLimit::Separate})
  {
  SCOPED_TRACE(sca::approachLimitName(mode));
  sca::CollisionAvoidanceParams unfiltered = params;
  unfiltered.interval_time_constant = 0.0;
  unfiltered.approach_limit = mode;
  unfiltered.activation_band = 0.0;  // the limit itself (its fade-in: ActivationBand... below)
  const double reach = params.approach_distance;
  ASSERT_GT(reach, 0.0);
  int limited = 0, free = 0;
  for (const Eigen::VectorXd& q : postures)
  {
    evaluate(q);
    // Pure eq. 10: the target at the effector.
    sca::CollisionAvoidance at_effector(model, robot, unfiltered);
    sca::AvoidanceOutput out0 = at_effector.makeOutput();
    std::vector<sca::EffectorTarget> near_targets(targets.size());
    for (std::size_t e = 0; e < targets.size(); ++e)
      near_targets[e] = {true, state.link_poses[robot.effectors[e].link_index].translation()};
    at_effector.step(state, result, near_targets, dt, out0);
    for (std::size_t e = 0; e < targets.size(); ++e)
    {
      const Eigen::Vector3d x = near_targets[e].position;
      const Eigen::Vector3d eq10 = out0.intervals[e].displacement;
      if (eq10.norm() < 1e-9)
        continue;
      const Eigen::Vector3d away = eq10.normalized();
      const Eigen::Vector3d across = away.unitOrthogonal();
      // Targets against the displacement (near and far) and across it.
      for (const Eigen::Vector3d& offset :
           {Eigen::Vector3d(-0.5 * reach * away), Eigen::Vector3d(-0.4 * away), Eigen::Vector3d(0.3 * across),
            Eigen::Vector3d(-0.4 * away + 0.3 * across)})
      {
        sca::CollisionAvoidance away_avoidance(model, robot, unfiltered);
        sca::AvoidanceOutput out1 = away_avoidance.makeOutput();
        std::vector<sca::EffectorTarget> far_targets = near_targets;
        far_targets[e].position = x + offset;
        away_avoidance.step(state, result, far_targets, dt, out1);
        const Eigen::Vector3d commanded = out1.commanded_targets[e] - x - eq10;  // what the target adds
        if (mode == sca::ApproachLimit::All)
        {
          // The target's offset, shortened to `reach`.
          EXPECT_LT((commanded - offset * std::min(1.0, reach / offset.norm())).norm(), 1e-9);
          (offset.norm() > reach ? limited : free)++;
        }
        else if (mode == sca::ApproachLimit::Against)
        {
          // Against the displacement at most `reach`; across it the target's own offset.
          EXPECT_NEAR(-away.dot(commanded), std::min(-away.dot(offset), reach), 1e-9);
          EXPECT_NEAR(across.dot(commanded), across.dot(offset), 1e-9);
          (-away.dot(offset) > reach ? limited : free)++;
        }
        else
        {
          // Against the displacement at most `reach`, and across it, on its own, at most
          // `reach`: the deep target's pull into the body leaves the pull along it whole.
          const Eigen::Vector3d offset_across = offset - away.dot(offset) * away;
          EXPECT_NEAR(-away.dot(commanded), std::min(-away.dot(offset), reach), 1e-9);
          EXPECT_LT((commanded - away.dot(commanded) * away -
                     offset_across * std::min(1.0, reach / offset_across.norm()))
                        .norm(),
                    1e-9);
          (-away.dot(offset) > reach || offset_across.norm() > reach ? limited : free)++;
        }
      }
    }
    // Recovery: the commanded target is the effector moved by eq. 10 whatever the target.
    sca::CollisionAvoidance recovering(model, robot, unfiltered);
    sca::AvoidanceOutput out = recovering.makeOutput();
    std::vector<sca::EffectorTarget> far_targets(targets.size());
    for (std::size_t e = 0; e < targets.size(); ++e)
      far_targets[e] = {true, Eigen::Vector3d(0.4, 0.0, 0.9)};
    sca::SelfDistanceResult red = result;
    red.minimum.distance = 0.0;
    recovering.step(state, red, far_targets, dt, out);
    ASSERT_TRUE(out.emergency_stop);
    std::string message;
    ASSERT_TRUE(recovering.resetEmergencyStop(true, "test", message));
    recovering.step(state, result, far_targets, dt, out);
    ASSERT_EQ(out.mode, sca::AvoidanceMode::Recovery);
    for (std::size_t e = 0; e < targets.size(); ++e)
    {
      EXPECT_FALSE(out.interval_active[e]);
      EXPECT_LT((out.commanded_targets[e] - (near_targets[e].position + out0.intervals[e].displacement)).norm(),
                1e-9);
    }
  }
  EXPECT_GE(limited, 5);  // both branches exercised
  EXPECT_GE(free, 5);
  }
}

// ---------------------------------------------------------------------------------------------
// Closed loop with the motion control core (eqs. 1-4, Section IV) and the self distance, the
// kinematic simulation being q <- q_cmd at 1 kHz: where the arm settles, and the margins the
// shipped gains give (the numbers are printed; config/humanoid.yaml documents them).
class ClosedLoopTest : public AvoidanceTest
{
protected:
  struct Run
  {
    double min_distance = 1e9;       // over the run
    double final_distance = 0.0;
    double final_error = 0.0;        // |target - wrist| at the end
    double final_speed = 0.0;        // wrist, mean over the last 0.5 s
    double commanded_error = 0.0;    // |commanded target - wrist| at the end
    double reach_time = -1.0;        // s, from the target switch, error < 1 mm from then on
    bool stopped = false;
    double walked = 0.0;  // m, the base's final distance from where it started
    Eigen::VectorXd q;
    sca::TaskInterval interval;
  };

  // Left wrist: to `start` (if given) for 3 s, then to `target` for `seconds`.
  // walking: false for the equilibria of a standing robot (paper Fig. 5).
  Run run(const Eigen::Vector3d* start, const Eigen::Vector3d& target, double seconds,
          const sca::CollisionAvoidanceParams& p, bool walking = true)
  {
    sca::MotionControlConfig mc_config =
        sca::parseMotionControlConfig(yaml["motion_control"], model, "motion_control");
    mc_config.walking.enabled = walking;
    sca::ClosedLoop loop(std::make_shared<const sca::KinematicModel>(model), robot, mc_config, p,
                         sca::parseKinematicSimConfig(yaml["simulation"], "simulation"));
    EXPECT_DOUBLE_EQ(loop.period(), dt);
    const int e = effector("left_arm");
    const int link = robot.effectors[e].link_index;
    Run r;
    const int before = start ? 3000 : 0;
    const int cycles = before + static_cast<int>(seconds / dt);
    std::vector<Eigen::Vector3d> wrist(cycles);
    for (int i = 0; i < cycles; ++i)
    {
      const bool main_phase = i >= before;
      targets[e].active = true;
      targets[e].position = main_phase ? target : *start;
      loop.step(targets);
      const sca::AvoidanceOutput& out = loop.avoidance();
      wrist[i] = loop.state().link_poses[link].translation();
      if (main_phase)
      {
        r.min_distance = std::min(r.min_distance, loop.distances().minimum.distance);
        if ((target - wrist[i]).norm() >= 1e-3)
          r.reach_time = -1.0;
        else if (r.reach_time < 0.0)
          r.reach_time = (i - before) * dt;
      }
      r.stopped = r.stopped || out.emergency_stop;
    }
    r.final_distance = loop.distances().minimum.distance;
    r.final_error = (target - wrist.back()).norm();
    r.final_speed = (wrist.back() - wrist[cycles - 1 - 500]).norm() / 0.5;
    r.commanded_error = (loop.avoidance().commanded_targets[e] - wrist.back()).norm();
    r.q = loop.positions();
    r.interval = loop.avoidance().intervals[e];
    r.walked = std::hypot(r.q[model.dofIndex("walk_x")], r.q[model.dofIndex("walk_y")]);
    return r;
  }
};

// Fig. 5(b), a standing robot: a wrist target inside the thigh/pelvis. The hand settles at the
// edge of its task interval (where the commanded target is), inside the yellow zone, far from the
// red zone; with the avoidance off the same target is reached through the body.
TEST_F(ClosedLoopTest, TargetInsideTheBodySettlesAtTheIntervalEdge)
{
  const Eigen::Vector3d target(0.0, 0.12, 0.55);
  const Run on = run(nullptr, target, 40.0, params, false);
  sca::CollisionAvoidanceParams off_params = params;
  off_params.enabled = false;
  const Run off = run(nullptr, target, 10.0, off_params);
  std::printf("[ closed loop ] target inside the body: avoidance on: min %.4f m, final %.4f m, hand %.4f m "
              "off target, %.2e m/s; off: min %.4f m\n",
              on.min_distance, on.final_distance, on.final_error, on.final_speed, off.min_distance);
  EXPECT_FALSE(on.stopped);
  EXPECT_GT(on.min_distance, 0.5 * params.zones.yellow_zone);  // the documented margin
  EXPECT_LT(on.final_distance, params.zones.yellow_zone);        // held inside the yellow zone
  EXPECT_GT(on.final_error, 0.005);                              // the interval is in use
  EXPECT_LT(on.commanded_error, 1e-3);                           // at the commanded target
  EXPECT_LT(on.final_speed, 1e-4);
  EXPECT_LT(off.min_distance, params.zones.red_zone);  // what the avoidance prevents
}

// Fig. 7: the same target with walking. The avoidance holds the hand back, the hand stalls, the
// robot walks (the body moves away from between the hand and its target) and reaches it; never
// near the red zone.
TEST_F(ClosedLoopTest, TargetInsideTheBodyIsReachedByWalking)
{
  const Eigen::Vector3d target(0.0, 0.12, 0.55);
  const Run on = run(nullptr, target, 30.0, params);
  std::printf("[ closed loop ] Fig. 7: min %.4f m, reached after %.2f s, error %.5f m, walked %.3f m\n",
              on.min_distance, on.reach_time, on.final_error, on.walked);
  EXPECT_FALSE(on.stopped);
  EXPECT_GT(on.min_distance, 0.5 * params.zones.yellow_zone);
  EXPECT_LT(on.final_error, 1e-3);
  EXPECT_GE(on.reach_time, 0.0);
  EXPECT_GT(on.walked, 0.02);
}

// The forearm against the body on the way to a target that some posture reaches outside the
// yellow zone: the joint center moves the arm in the nullspace and the target is reached.
TEST_F(ClosedLoopTest, ForearmAgainstTheBodyTargetStillReached)
{
  const Eigen::Vector3d target(0.08, 0.12, 0.55);
  const Run on = run(nullptr, target, 15.0, params);
  sca::CollisionAvoidanceParams off_params = params;
  off_params.enabled = false;
  const Run off = run(nullptr, target, 10.0, off_params);
  std::printf("[ closed loop ] forearm case: on: min %.4f m, reached after %.2f s, error %.5f m; "
              "off: min %.4f m\n",
              on.min_distance, on.reach_time, on.final_error, off.min_distance);
  EXPECT_FALSE(on.stopped);
  EXPECT_GT(on.min_distance, 0.5 * params.zones.yellow_zone);
  EXPECT_LT(on.final_error, 1e-3);
  EXPECT_GE(on.reach_time, 0.0);
  EXPECT_LT(off.final_distance, params.zones.yellow_zone);  // without avoidance it stays inside
}

// A target across the body, reached at full speed from the far side (the plough-through case
// the approach distance exists for): no red zone, and the target is reached.
TEST_F(ClosedLoopTest, FarTargetAcrossTheBodyDoesNotPloughThrough)
{
  const Eigen::Vector3d start(0.1, 0.35, 0.65), target(0.1, -0.3, 0.7);
  const Run on = run(&start, target, 10.0, params);
  sca::CollisionAvoidanceParams off_params = params;
  off_params.enabled = false;
  const Run off = run(&start, target, 10.0, off_params);
  std::printf("[ closed loop ] across the body: on: min %.4f m, error %.5f m; off: min %.4f m\n",
              on.min_distance, on.final_error, off.min_distance);
  EXPECT_FALSE(on.stopped);
  EXPECT_GT(on.min_distance, 0.5 * params.zones.yellow_zone);
  EXPECT_LT(off.min_distance, params.zones.red_zone);
}

// ---------------------------------------------------------------------------------------------
// The YAML section: the shipped defaults load; every bad entry is refused naming it.
TEST_F(AvoidanceTest, ShippedDefaultsAreSane)
{
  EXPECT_TRUE(params.enabled);
  // Beyond the paper (its rule is the smallest pair): every pair inside the yellow zone pushes
  // (config/humanoid.yaml says why).
  EXPECT_EQ(params.pairs, sca::PairSelection::All);
  EXPECT_LT(params.zones.red_zone, params.zones.yellow_zone);
  for (const char* walking : {"walk_x", "walk_y", "walk_yaw"})
    EXPECT_TRUE(params.locked[dof(walking)]) << walking;
}

void expectRefused(const YAML::Node& root, const sca::KinematicModel& model,
                   const sca::RobotConfig& robot, const std::string& entry)
{
  try
  {
    sca::parseCollisionAvoidanceParams(root, model, robot);
    ADD_FAILURE() << "accepted a bad " << entry;
  }
  catch (const sca::ConfigError& error)
  {
    EXPECT_EQ(std::string(error.what()).rfind(entry, 0), 0u) << error.what();
  }
}

TEST_F(AvoidanceTest, BadEntriesAreNamed)
{
  auto edited = [&](const std::function<void(YAML::Node)>& edit) {
    YAML::Node copy = YAML::Clone(yaml);
    edit(copy["collision_avoidance"]);
    return copy;
  };
  expectRefused(edited([](YAML::Node s) { s["pairs"] = "some"; }), model, robot,
                "collision_avoidance.pairs");
  expectRefused(edited([](YAML::Node s) { s["spring_constant"] = -1.0; }), model, robot,
                "collision_avoidance.spring_constant");
  expectRefused(edited([](YAML::Node s) { s.remove("step_width"); }), model, robot,
                "collision_avoidance.step_width");
  expectRefused(edited([](YAML::Node s) { s["compliance"]["joints"]["l_elbw"] = 1.0; }), model,
                robot, "collision_avoidance.compliance.joints.l_elbw");
  expectRefused(edited([](YAML::Node s) { s["compliance"]["joints"]["l_elbow"] = 0.0; }), model,
                robot, "collision_avoidance.compliance.joints.l_elbow");
  expectRefused(edited([](YAML::Node s) { s["compliance"]["locked"].push_back("walk_z"); }), model,
                robot, "collision_avoidance.compliance.locked[");
  expectRefused(edited([](YAML::Node s) { s["compliance"]["default"] = "heavy"; }), model, robot,
                "collision_avoidance.compliance.default");
  expectRefused(edited([](YAML::Node s) { s["compliance"]["stiff"] = 1.0; }), model, robot,
                "collision_avoidance.compliance.stiff");
  expectRefused(edited([](YAML::Node s) { s["interval_time_constant"] = -0.1; }), model, robot,
                "collision_avoidance.interval_time_constant");
  expectRefused(edited([](YAML::Node s) { s["enabled"] = "maybe"; }), model, robot,
                "collision_avoidance.enabled");
  expectRefused(edited([](YAML::Node s) { s["step_widht"] = 1.0; }), model, robot,
                "collision_avoidance.step_widht");
  expectRefused(edited([](YAML::Node s) { s["approach_limit"] = "some"; }), model, robot,
                "collision_avoidance.approach_limit");
  YAML::Node missing = YAML::Clone(yaml);
  missing.remove("collision_avoidance");
  expectRefused(missing, model, robot, "collision_avoidance");

  // Run-time changes are validated too and keep the old values when refused.
  sca::CollisionAvoidance avoidance(model, robot, params);
  sca::CollisionAvoidanceParams bad = params;
  bad.zones.red_zone = bad.zones.yellow_zone + 0.01;
  EXPECT_THROW(avoidance.setParams(bad), sca::ConfigError);
  EXPECT_EQ(avoidance.params().zones.red_zone, params.zones.red_zone);
}

// The names in the error texts are the names the parser takes: each listed name parses and
// names its value again, and a refused name's error lists them all.
TEST_F(AvoidanceTest, ErrorTextsListEveryNameTheParserTakes)
{
  EXPECT_EQ(sca::pairSelectionChoices(), "'smallest' or 'all'");
  EXPECT_EQ(sca::approachLimitChoices(), "'all', 'against' or 'separate'");
  for (const sca::PairSelection value : {sca::PairSelection::Smallest, sca::PairSelection::All})
  {
    const std::string name = sca::pairSelectionName(value);
    EXPECT_NE(sca::pairSelectionChoices().find("'" + name + "'"), std::string::npos) << name;
    sca::PairSelection parsed = value == sca::PairSelection::All ? sca::PairSelection::Smallest
                                                                   : sca::PairSelection::All;
    ASSERT_TRUE(sca::parsePairSelection(name, parsed)) << name;
    EXPECT_EQ(parsed, value) << name;
  }
  for (const sca::ApproachLimit value :
       {sca::ApproachLimit::All, sca::ApproachLimit::Against, sca::ApproachLimit::Separate})
  {
    const std::string name = sca::approachLimitName(value);
    EXPECT_NE(sca::approachLimitChoices().find("'" + name + "'"), std::string::npos) << name;
    sca::ApproachLimit parsed =
        value == sca::ApproachLimit::All ? sca::ApproachLimit::Separate : sca::ApproachLimit::All;
    ASSERT_TRUE(sca::parseApproachLimit(name, parsed)) << name;
    EXPECT_EQ(parsed, value) << name;
  }
  sca::PairSelection pairs = sca::PairSelection::All;
  EXPECT_FALSE(sca::parsePairSelection("largest", pairs));
  sca::ApproachLimit limit = sca::ApproachLimit::All;
  EXPECT_FALSE(sca::parseApproachLimit("sideways", limit));

  YAML::Node copy = YAML::Clone(yaml);
  copy["collision_avoidance"]["approach_limit"] = "sideways";
  try
  {
    sca::parseCollisionAvoidanceParams(copy, model, robot);
    ADD_FAILURE() << "approach_limit 'sideways' was accepted";
  }
  catch (const sca::ConfigError& e)
  {
    EXPECT_NE(std::string(e.what()).find(sca::approachLimitChoices() + ", got 'sideways'"), std::string::npos)
        << e.what();
  }
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

// Kinematics per control cycle on the shipped humanoid (urdf/humanoid.urdf): forward kinematics
// of every link plus the Jacobians a cycle needs: the two effector position Jacobians of the
// motion control (eqs. 1-3) and the two closest-point Jacobians of the smallest pair, whose
// difference is J_p of eqs. 7-9.
#include <self_collision_avoidance/kinematics.h>

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
using self_collision_avoidance::KinematicModel;
using self_collision_avoidance::KinematicState;

const KinematicModel& humanoid()
{
  static const KinematicModel model =
      KinematicModel::fromUrdfFile(std::string(SCA_SOURCE_DIR) + "/urdf/humanoid.urdf");
  return model;
}

// Configurations inside the joint limits, cycled through so that every iteration computes a
// different pose.
std::vector<Eigen::VectorXd> configurations(const KinematicModel& model, int count)
{
  std::mt19937 rng(2006);
  std::vector<Eigen::VectorXd> result;
  for (int k = 0; k < count; ++k)
  {
    Eigen::VectorXd q(model.dofCount());
    for (int i = 0; i < model.dofCount(); ++i)
    {
      const auto& dof = model.dofs()[i];
      const double lower = std::isfinite(dof.lower) ? dof.lower : -M_PI;
      const double upper = std::isfinite(dof.upper) ? dof.upper : M_PI;
      q[i] = std::uniform_real_distribution<double>(lower, upper)(rng);
    }
    result.push_back(q);
  }
  return result;
}

int requireLink(const KinematicModel& model, const char* name)
{
  const int link = model.linkIndex(name);
  if (link < 0)
    throw std::runtime_error(std::string("humanoid has no link ") + name);
  return link;
}

void BM_ForwardKinematics(benchmark::State& bench)
{
  const KinematicModel& model = humanoid();
  KinematicState state = model.makeState();
  const std::vector<Eigen::VectorXd> qs = configurations(model, 64);
  std::size_t k = 0;
  for (auto _ : bench)
  {
    model.forwardKinematics(qs[k++ % qs.size()], state);
    benchmark::DoNotOptimize(state.link_poses.data());
    benchmark::ClobberMemory();
  }
  bench.counters["links"] = model.linkCount();
  bench.counters["dofs"] = model.dofCount();
}
BENCHMARK(BM_ForwardKinematics);

void BM_Kinematics(benchmark::State& bench)
{
  const KinematicModel& model = humanoid();
  KinematicState state = model.makeState();
  const std::vector<Eigen::VectorXd> qs = configurations(model, 64);
  const int l_wrist = requireLink(model, "l_wrist");
  const int r_wrist = requireLink(model, "r_wrist");
  // A typical smallest pair (paper Fig. 5c): the left forearm against the torso.
  const int forearm = requireLink(model, "l_forearm");
  const int torso = requireLink(model, "torso");
  const Eigen::Vector3d on_forearm(0.0, 0.0, -0.1);  // link frame
  const Eigen::Vector3d on_torso(0.1, 0.1, 0.15);
  Eigen::MatrixXd J_effectors(6, model.dofCount());  // stacked, as the motion control uses it
  Eigen::MatrixXd J_a(3, model.dofCount());
  Eigen::MatrixXd J_b(3, model.dofCount());
  std::size_t k = 0;
  for (auto _ : bench)
  {
    model.forwardKinematics(qs[k++ % qs.size()], state);
    model.pointJacobian(state, l_wrist, state.link_poses[l_wrist].translation(), J_effectors.topRows(3));
    model.pointJacobian(state, r_wrist, state.link_poses[r_wrist].translation(), J_effectors.bottomRows(3));
    model.pointJacobian(state, forearm, state.link_poses[forearm] * on_forearm, J_a);
    model.pointJacobian(state, torso, state.link_poses[torso] * on_torso, J_b);
    benchmark::DoNotOptimize(J_effectors.data());
    benchmark::DoNotOptimize(J_a.data());
    benchmark::DoNotOptimize(J_b.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Kinematics);

void BM_SpatialJacobian(benchmark::State& bench)
{
  const KinematicModel& model = humanoid();
  KinematicState state = model.makeState();
  model.forwardKinematics(configurations(model, 1).front(), state);
  const int l_wrist = requireLink(model, "l_wrist");
  Eigen::MatrixXd J(6, model.dofCount());
  for (auto _ : bench)
  {
    model.spatialJacobian(state, l_wrist, state.link_poses[l_wrist].translation(), J);
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_SpatialJacobian);
}  // namespace

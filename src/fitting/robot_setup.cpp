// The robot level of the fit: the capsule model's pairs, the rigid ones and the rest posture (see
// capsule_fit.h; the separation search of the other exclusions is pair_separation.cpp).
#include <self_collision_avoidance/fitting/capsule_fit.h>
#include <self_collision_avoidance/fitting/detail.h>

#include <self_collision_avoidance/self_distance.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace self_collision_avoidance
{
using namespace fitting_detail;

CapsuleModel makeCapsuleModel(const KinematicModel& model, const std::vector<Segment>& segments)
{
  CapsuleModel capsules;
  capsules.segments = segments;
  for (Segment& s : capsules.segments)
  {
    s.link_index = model.linkIndex(s.link);
    if (s.link_index < 0)
      throw std::invalid_argument("makeCapsuleModel: unknown link '" + s.link + "'");
    if (s.fine.empty())
      s.fine.push_back(s.coarse);
  }
  const int n = static_cast<int>(capsules.segments.size());
  for (int a = 0; a < n; ++a)
  {
    for (int b = a + 1; b < n; ++b)
    {
      bool adjacent = true;
      for (int link : model.linksBetween(capsules.segments[a].link_index, capsules.segments[b].link_index))
        if (capsules.segmentIndex(model.linkName(link)) >= 0)
          adjacent = false;
      (adjacent ? capsules.excluded : capsules.pairs).push_back(SegmentPair{a, b});
    }
  }
  return capsules;
}

std::vector<SegmentPair> rigidPairs(const KinematicModel& model, const CapsuleModel& capsules)
{
  std::vector<SegmentPair> out;
  for (const SegmentPair& pair : capsules.pairs)
    if (pathDofs(model, capsules.segments[pair.a].link_index, capsules.segments[pair.b].link_index).empty())
      out.push_back(pair);
  return out;
}

namespace
{
// The search of findRestPosture on one model: distances, the push of eq. 9 and the random
// postures.
class RestPostureSearch
{
public:
  RestPostureSearch(const KinematicModel& model, const CapsuleModel& capsules, const Zones& zones,
                    const RestPostureOptions& options)
    : model_(model)
    , capsules_(capsules)
    , options_(options)
    , target_(zones.yellow_zone + options.margin)
    , distance_(model, capsules, zones)
    , result_(distance_.makeResult())
    , state_(model.makeState())
    , ja_(3, model.dofCount())
    , jb_(3, model.dofCount())
  {}

  bool movable(int dof) const
  {
    return options_.movable.empty() || options_.movable[static_cast<std::size_t>(dof)];
  }

  // The distance a clear posture has at least.
  double target() const { return target_; }

  // The smallest checked distance at q (the closest pair stays in result_).
  double evaluate(const Eigen::VectorXd& q)
  {
    model_.forwardKinematics(q, state_);
    distance_.compute(state_, result_);
    return result_.minimum.distance;
  }

  // The virtual-force push of eq. 9 with C = I: dq = J_p^T n s, J_p = J_b - J_a, s chosen so the
  // first-order gap change n^T J_p dq equals the missing distance (plus a little, so it ends
  // beyond the target rather than on it).
  Eigen::VectorXd push(Eigen::VectorXd q, int& iterations)
  {
    for (iterations = 0; iterations < options_.max_iterations; ++iterations)
    {
      const double d = evaluate(q);
      if (d >= target_)
        break;
      const PairDistance& p = result_.minimum;
      model_.pointJacobian(state_, p.link_a, p.point_a, ja_);
      model_.pointJacobian(state_, p.link_b, p.point_b, jb_);
      const Eigen::VectorXd g = (jb_ - ja_).transpose() * p.normal;
      const double g2 = g.squaredNorm();
      if (!(g2 > 1e-12))
        break;  // no DOF moves this pair apart
      Eigen::VectorXd dq = g * ((target_ - d) * 1.2 + 1e-4) / g2;
      for (int i = 0; i < model_.dofCount(); ++i)
        if (!movable(i))
          dq[i] = 0.0;
      const double largest = dq.cwiseAbs().maxCoeff();
      if (largest > options_.max_step)
        dq *= options_.max_step / largest;
      const Eigen::VectorXd next = clampToLimits(model_, q + dq);
      if ((next - q).norm() < 1e-12)
        break;  // pinned at the limits
      q = next;
    }
    return q;
  }

  // Random postures around the middle, growing spread: the clear one nearest to the middle (in
  // range-normalised units); empty if none is clear.
  Eigen::VectorXd nearestClearRandom(const Eigen::VectorXd& middle)
  {
    std::mt19937 rng(options_.seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    Eigen::VectorXd half_range(model_.dofCount());
    for (int i = 0; i < model_.dofCount(); ++i)
    {
      double lo, hi;
      dofRange(model_.dofs()[i], lo, hi);
      half_range[i] = std::min(0.5 * (hi - lo), 0.5 * options_.max_mid_range);
    }
    double best_cost = std::numeric_limits<double>::infinity();
    Eigen::VectorXd best;
    for (int k = 0; k < options_.random_trials; ++k)
    {
      const double spread = std::min(1.0, 0.05 + k * 1.0 / options_.random_trials);
      Eigen::VectorXd candidate(model_.dofCount());
      for (int i = 0; i < model_.dofCount(); ++i)
        candidate[i] = middle[i] + (movable(i) ? spread * half_range[i] * unit(rng) : 0.0);
      candidate = clampToLimits(model_, candidate);
      const double cost = (candidate - middle).cwiseQuotient(half_range.cwiseMax(1e-9)).norm();
      if (cost >= best_cost)
        continue;
      if (evaluate(candidate) >= target_)
      {
        best_cost = cost;
        best = candidate;
      }
    }
    return best;
  }

  // The result for posture q.
  void finish(const Eigen::VectorXd& q, RestPostureResult& out)
  {
    out.q = q;
    out.min_distance = evaluate(q);
    out.clear = out.min_distance >= target_;
    if (result_.minimum.link_a >= 0)
      out.closest_pair = model_.linkName(result_.minimum.link_a) + " - " + model_.linkName(result_.minimum.link_b);
    if (!out.clear)
      out.blockers = restBlockers(model_, capsules_, q, target_, options_.seed);
  }

private:
  const KinematicModel& model_;
  const CapsuleModel& capsules_;
  const RestPostureOptions& options_;
  const double target_;
  const SelfDistanceCalculator distance_;
  SelfDistanceResult result_;
  KinematicState state_;
  Eigen::MatrixXd ja_, jb_;
};
}  // namespace

RestPostureResult findRestPosture(const KinematicModel& model, const CapsuleModel& capsules, const Zones& zones,
                                  const RestPostureOptions& options)
{
  RestPostureResult out;
  Eigen::VectorXd middle = middlePosture(model, options.max_mid_range);
  for (int i = 0; i < model.dofCount(); ++i)
    if (!options.movable.empty() && !options.movable[static_cast<std::size_t>(i)])
      middle[i] = std::min(std::max(0.0, model.dofs()[static_cast<std::size_t>(i)].lower),
                           model.dofs()[static_cast<std::size_t>(i)].upper);
  out.q = middle;
  out.method = "mid-range";
  if (capsules.pairs.empty())
  {
    out.min_distance = std::numeric_limits<double>::infinity();
    out.clear = true;
    return out;
  }
  RestPostureSearch search(model, capsules, zones, options);
  if (search.evaluate(middle) >= search.target())
  {
    search.finish(middle, out);
    return out;
  }
  int iterations = 0;
  const Eigen::VectorXd q = search.push(middle, iterations);
  out.iterations = iterations;
  if (search.evaluate(q) >= search.target())
  {
    out.method = "mid-range, pushed apart by the virtual-force map of eq. 9 (" + std::to_string(iterations) + " steps)";
    search.finish(q, out);
    return out;
  }
  const Eigen::VectorXd best = search.nearestClearRandom(middle);
  if (best.size() == 0)
  {
    out.method = "mid-range, pushed apart by eq. 9 and " + std::to_string(options.random_trials) +
                 " random postures: none clear of the yellow zone";
    search.finish(q, out);
    return out;
  }
  out.method = "random posture nearest to mid-range that is clear (" + std::to_string(options.random_trials) +
               " tried, seed " + std::to_string(options.seed) + ")";
  search.finish(best, out);
  return out;
}

}  // namespace self_collision_avoidance

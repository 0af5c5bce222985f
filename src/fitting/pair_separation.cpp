// The separation search of a pair: the largest distance of its fine models over the DOFs on the
// tree path between its links (see capsule_fit.h, pathDofs, separatePair, choosePairs), and the
// pairs that keep a rest posture from being clear (restBlockers).
#include <self_collision_avoidance/fitting/capsule_fit.h>
#include <self_collision_avoidance/fitting/detail.h>
#include <self_collision_avoidance/fitting/robot_yaml.h>

#include <self_collision_avoidance/segment_distance.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <utility>

namespace self_collision_avoidance
{
namespace fitting_detail
{
void dofRange(const Dof& dof, double& lo, double& hi)
{
  lo = std::isfinite(dof.lower) ? dof.lower : -kPi;
  hi = std::isfinite(dof.upper) ? dof.upper : kPi;
}

Eigen::VectorXd middlePosture(const KinematicModel& model, double max_mid_range)
{
  Eigen::VectorXd q(model.dofCount());
  for (int i = 0; i < model.dofCount(); ++i)
  {
    const Dof& d = model.dofs()[i];
    if (std::isfinite(d.lower) && std::isfinite(d.upper) && d.upper - d.lower <= max_mid_range)
      q[i] = 0.5 * (d.lower + d.upper);
    else
      q[i] = std::min(std::max(0.0, d.lower), d.upper);
  }
  return q;
}

Eigen::VectorXd clampToLimits(const KinematicModel& model, Eigen::VectorXd q)
{
  for (int i = 0; i < model.dofCount(); ++i)
    q[i] = std::min(std::max(q[i], model.dofs()[i].lower), model.dofs()[i].upper);
  return q;
}

double fineDistance(const CapsuleModel& capsules, const SegmentPair& pair, const KinematicState& state)
{
  const Segment& a = capsules.segments[pair.a];
  const Segment& b = capsules.segments[pair.b];
  const Eigen::Isometry3d& ta = state.link_poses[a.link_index];
  const Eigen::Isometry3d& tb = state.link_poses[b.link_index];
  double best = std::numeric_limits<double>::infinity();
  for (const Primitive& pa : a.fine)
  {
    const Vec3 a0 = ta * pa.a, a1 = ta * pa.b;
    for (const Primitive& pb : b.fine)
      best = std::min(best, sweptLineDistance(a0, a1, pa.radius, tb * pb.a, tb * pb.b, pb.radius).distance);
  }
  return best;
}
}  // namespace fitting_detail

using namespace fitting_detail;

namespace
{
// A point of the search: the path DOFs' values and the pair's distance there.
struct Probe
{
  Eigen::VectorXd x;
  double d;
};

// The search of separatePair over the path DOFs of one pair: evaluations, the best points kept
// for the ascent, the grid, the random points and the coordinate ascent.
class SeparationSearch
{
public:
  // sign 1: the largest distance; -1: the smallest (distances and stop_at are then negated).
  SeparationSearch(const KinematicModel& model, const CapsuleModel& capsules, const SegmentPair& pair,
                   const std::vector<int>& dofs, double stop_at, const SeparationOptions& options, double sign = 1.0)
    : sign_(sign)
    , model_(model)
    , capsules_(capsules)
    , pair_(pair)
    , dofs_(dofs)
    , stop_at_(stop_at)
    , options_(options)
    , state_(model.makeState())
    , q_(middlePosture(model, 2.0 * kPi))
    , lo_(dofs.size())
    , hi_(dofs.size())
    , best_{Eigen::VectorXd(), -std::numeric_limits<double>::infinity()}
  {
    for (std::size_t i = 0; i < dofs.size(); ++i)
    {
      dofRange(model.dofs()[dofs[i]], lo_[i], hi_[i]);
      continuous_.push_back(!std::isfinite(model.dofs()[dofs[i]].lower));
    }
  }

  bool done() const { return best_.d >= stop_at_; }
  const Probe& best() const { return best_; }
  int evaluations() const { return evaluations_; }
  // The full joint vector of a point.
  Eigen::VectorXd posture(const Eigen::VectorXd& x) const
  {
    Eigen::VectorXd q = q_;
    for (std::size_t i = 0; i < dofs_.size(); ++i)
      q[dofs_[i]] = x[i];
    return q;
  }

  double evaluate(const Eigen::VectorXd& x)
  {
    model_.forwardKinematics(posture(x), state_);
    const double d = sign_ * fineDistance(capsules_, pair_, state_);
    ++evaluations_;
    if (d > best_.d)
      best_ = Probe{x, d};
    // The best few points (distinct evaluations), largest first: where the ascent starts.
    const auto at = std::find_if(starts_.begin(), starts_.end(), [&](const Probe& p) { return d > p.d; });
    if (static_cast<int>(at - starts_.begin()) < options_.ascent_starts)
    {
      starts_.insert(at, Probe{x, d});
      if (static_cast<int>(starts_.size()) > options_.ascent_starts)
        starts_.pop_back();
    }
    return d;
  }

  // Every point of a grid of n per DOF (a continuous joint: n over one turn, the end left out as
  // it is the start); returns the spacing per DOF.
  Eigen::VectorXd grid()
  {
    const int d = static_cast<int>(dofs_.size());
    const int root = static_cast<int>(std::floor(std::pow(options_.grid_budget, 1.0 / d) + 1e-9));
    const int n = std::max(3, std::min(64, root));
    Eigen::VectorXd spacing(d), x(d);
    for (int i = 0; i < d; ++i)
      spacing[i] = (hi_[i] - lo_[i]) / (continuous_[i] ? n : n - 1);
    std::vector<int> index(d, 0);
    while (!done())
    {
      for (int i = 0; i < d; ++i)
        x[i] = lo_[i] + spacing[i] * index[i];
      evaluate(x);
      int k = 0;
      while (k < d && ++index[k] == n)
        index[k++] = 0;
      if (k == d)
        break;
    }
    return spacing;
  }

  // `samples` uniform random points, the generator seeded with the seed and the pair's links (so
  // a pair's points do not depend on which pairs were searched before); returns the initial
  // ascent step per DOF.
  Eigen::VectorXd randomPoints()
  {
    const int d = static_cast<int>(dofs_.size());
    std::seed_seq seq{options_.seed, static_cast<std::uint32_t>(capsules_.segments[pair_.a].link_index),
                      static_cast<std::uint32_t>(capsules_.segments[pair_.b].link_index)};
    std::mt19937 rng(seq);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Eigen::VectorXd x(d);
    for (int k = 0; k < options_.samples && !done(); ++k)
    {
      for (int i = 0; i < d; ++i)
        x[i] = lo_[i] + (hi_[i] - lo_[i]) * unit(rng);
      evaluate(x);
    }
    Eigen::VectorXd step(d);
    for (int i = 0; i < d; ++i)
      step[i] = 0.125 * (hi_[i] - lo_[i]);
    return step;
  }

  // Coordinate ascent from each start: each DOF tries +-step (clamped into its limits), the
  // first move that raises the distance is taken; the steps halve when none does.
  void ascend(const Eigen::VectorXd& initial_step)
  {
    const std::vector<Probe> starts = starts_;
    for (const Probe& start : starts)
    {
      Probe at = start;
      Eigen::VectorXd step = initial_step;
      for (int it = 0; it < 1000 && !done() && step.maxCoeff() > options_.tolerance; ++it)
      {
        if (!improve(at, step))
          step *= 0.5;
      }
      if (done())
        return;
    }
  }

private:
  bool improve(Probe& at, const Eigen::VectorXd& step)
  {
    for (std::size_t i = 0; i < dofs_.size(); ++i)
    {
      for (double dir : {1.0, -1.0})
      {
        Eigen::VectorXd y = at.x;
        y[i] = at.x[i] + dir * step[i];
        if (!continuous_[i])
          y[i] = std::min(std::max(y[i], lo_[i]), hi_[i]);
        if (y[i] == at.x[i])
          continue;
        const double d = evaluate(y);
        if (d > at.d + 1e-12)
        {
          at = Probe{y, d};
          return true;
        }
      }
    }
    return false;
  }

  const KinematicModel& model_;
  const CapsuleModel& capsules_;
  const SegmentPair pair_;
  const std::vector<int>& dofs_;
  const double sign_;
  const double stop_at_;
  const SeparationOptions& options_;
  KinematicState state_;
  const Eigen::VectorXd q_;  // the DOFs off the path: any value (the middle)
  std::vector<double> lo_, hi_;
  std::vector<bool> continuous_;
  Probe best_;
  std::vector<Probe> starts_;
  int evaluations_ = 0;
};

bool atLimit(const Dof& dof, double q)
{
  const double tolerance = 1e-6;
  return (std::isfinite(dof.lower) && q <= dof.lower + tolerance) ||
         (std::isfinite(dof.upper) && q >= dof.upper - tolerance);
}

std::string joined(const std::vector<std::string>& names)
{
  std::string out;
  for (const std::string& n : names)
    out += (out.empty() ? "" : ", ") + n;
  return out;
}

// What to change for a blocker: it cannot reach the target on its own, or it can but the search
// found no posture where it and the other pairs are clear together.
std::string blockerAdvice(const RestBlocker& b, double target)
{
  const std::string widen = b.at_limit.empty() ? "" : "widen the joint limits of " + joined(b.at_limit) + ", or ";
  if (b.reachable < target)
    return "over its own path DOFs (" + joined(b.dofs) + ") it gets at most " + fixedDecimals(b.reachable * 1e3, 1) +
           " mm apart: exclude it if the links cannot meet, or " + widen + "lower the rest margin" +
           (b.at_limit.empty() ? " (no joint limit binds where it is farthest apart)" : "");
  return "it gets " + fixedDecimals(b.reachable * 1e3, 1) +
         " mm apart on its own, but no posture found clears it and the other pairs together: " + widen +
         "exclude a pair it conflicts with that cannot meet" + (b.at_limit.empty() ? ", or lower the rest margin" : "");
}
}  // namespace

std::vector<int> pathDofs(const KinematicModel& model, int link_a, int link_b)
{
  std::vector<int> dofs;
  for (int j : pathJoints(model, link_a, link_b))
    dofs.push_back(model.joints()[j].dof);
  std::sort(dofs.begin(), dofs.end());
  dofs.erase(std::unique(dofs.begin(), dofs.end()), dofs.end());
  return dofs;
}

PairSeparation separatePair(const KinematicModel& model, const CapsuleModel& capsules, const SegmentPair& pair,
                            double stop_at, const SeparationOptions& options)
{
  PairSeparation out;
  out.pair = pair;
  out.dofs = pathDofs(model, capsules.segments[pair.a].link_index, capsules.segments[pair.b].link_index);
  for (int d : out.dofs)
    out.dof_names.push_back(model.dofs()[d].name);
  SeparationSearch search(model, capsules, pair, out.dofs, stop_at, options);
  if (out.dofs.empty())
    search.evaluate(Eigen::VectorXd());
  else
  {
    out.sampled = static_cast<int>(out.dofs.size()) > options.max_grid_dofs;
    const Eigen::VectorXd step = out.sampled ? search.randomPoints() : search.grid();
    search.ascend(step);
  }
  out.max_distance = search.best().d;
  out.q = search.posture(search.best().x);
  out.evaluations = search.evaluations();
  return out;
}

double closestApproach(const KinematicModel& model, const CapsuleModel& capsules, const SegmentPair& pair,
                       double stop_below, const SeparationOptions& options)
{
  const std::vector<int> dofs =
      pathDofs(model, capsules.segments[pair.a].link_index, capsules.segments[pair.b].link_index);
  SeparationSearch search(model, capsules, pair, dofs, -stop_below, options, -1.0);
  if (dofs.empty())
    search.evaluate(Eigen::VectorXd());
  else
    search.ascend(static_cast<int>(dofs.size()) > options.max_grid_dofs ? search.randomPoints() : search.grid());
  return -search.best().d;
}

FittedPairs choosePairs(const KinematicModel& model, const std::vector<Segment>& segments, const Zones& zones,
                        const SeparationOptions& options)
{
  FittedPairs out;
  out.search = options;
  out.yellow_zone = zones.yellow_zone;
  const CapsuleModel capsules = makeCapsuleModel(model, segments);
  out.adjacent = capsules.excluded;
  out.checked = capsules;
  out.checked.pairs.clear();
  // Axes within the yellow zone of one point: the parts between them are no wider than the zone
  // the avoidance keeps free, so they are parts of that joint, not bodies it could keep apart.
  out.group_tolerance = zones.yellow_zone;
  const std::vector<JointGroup> groups = jointGroups(model, out.group_tolerance);
  for (const SegmentPair& pair : capsules.pairs)
  {
    const int la = capsules.segments[pair.a].link_index, lb = capsules.segments[pair.b].link_index;
    const std::vector<int> joints = pathJoints(model, la, lb);
    const int group = neighbourGroup(groups, joints);
    if (group >= 0)
    {
      NeighbourPair n{pair, {}, groups[group].spread,
                      closestApproach(model, capsules, pair, zones.red_zone, options)};
      for (int j : joints)
        n.joints.push_back(model.joints()[j].name);
      out.neighbours.push_back(n);
      continue;
    }
    // The search stops at the yellow zone: whether the pair gets out of it is all that decides.
    const PairSeparation s = separatePair(model, capsules, pair, zones.yellow_zone, options);
    if (s.dofs.empty())
      out.rigid.push_back(s);
    else
    {
      ++out.searched;
      out.sampled += s.sampled ? 1 : 0;
      if (s.max_distance < zones.yellow_zone)
        out.inseparable.push_back(s);
      else
        out.checked.pairs.push_back(pair);
    }
  }
  for (const NeighbourPair& n : out.neighbours)
    out.checked.excluded.push_back(n.pair);
  for (const std::vector<PairSeparation>* list : {&out.rigid, &out.inseparable})
    for (const PairSeparation& s : *list)
      out.checked.excluded.push_back(s.pair);
  return out;
}

FittedPairs choosePairs(const KinematicModel& model, const std::vector<Segment>& segments, const Zones& zones,
                        int samples, std::uint32_t seed)
{
  SeparationOptions options;
  options.samples = samples;
  options.seed = seed;
  return choosePairs(model, segments, zones, options);
}

std::vector<RestBlocker> fitting_detail::restBlockers(const KinematicModel& model, const CapsuleModel& checked,
                                                      const Eigen::VectorXd& q, double target, std::uint32_t seed)
{
  KinematicState state = model.makeState();
  model.forwardKinematics(q, state);
  std::vector<RestBlocker> out;
  SeparationOptions options;
  options.seed = seed;
  for (const SegmentPair& pair : checked.pairs)
  {
    const double d = fineDistance(checked, pair, state);
    if (d >= target)
      continue;
    RestBlocker b;
    b.pair = pair;
    b.name = pairName(checked, pair);
    b.distance = d;
    const PairSeparation s = separatePair(model, checked, pair, target, options);
    b.reachable = s.max_distance;
    b.dofs = s.dof_names;
    // Short on its own: the limits where it is farthest apart bind; else those of the posture found.
    const Eigen::VectorXd& where = b.reachable < target ? s.q : q;
    for (std::size_t i = 0; i < s.dofs.size(); ++i)
      if (atLimit(model.dofs()[s.dofs[i]], where[s.dofs[i]]))
        b.at_limit.push_back(s.dof_names[i]);
    b.advice = blockerAdvice(b, target);
    out.push_back(b);
  }
  std::sort(out.begin(), out.end(), [](const RestBlocker& x, const RestBlocker& y) { return x.distance < y.distance; });
  return out;
}

}  // namespace self_collision_avoidance

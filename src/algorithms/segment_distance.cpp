#include <self_collision_avoidance/segment_distance.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace self_collision_avoidance
{
namespace
{
// Core closest points closer than this (m) are treated as coinciding: the direction between
// them is then rounding noise and the normal comes from the axes instead. Far below any
// physical length of a robot, far above double rounding on metre-sized coordinates (~1e-16).
constexpr double kCoincidentPoints = 1e-12;
// Two axes whose unit vectors have a cross product shorter than this are parallel for the
// purpose of the contact normal (the sine of ~1e-9 rad).
constexpr double kParallelSine = 1e-9;
// A well-conditioned interior stationary point inside the parameter square is the minimum and
// ends the search; "well-conditioned" means det / (|u|^2 |v|^2) = sin^2(angle between the axes)
// above this. Below it (nearly parallel axes) the interior solve is only one candidate among
// the others (see closestPointsSegmentSegment).
constexpr double kWellConditioned = 1e-8;

double clamp01(double x) { return std::min(1.0, std::max(0.0, x)); }
}  // namespace

// f(s, t) = |(a0 + s u) - (b0 + t v)|^2 is a convex quadratic on the unit square [0,1]^2. Its
// minimum is either the interior stationary point or lies on one of the four edges, where it is
// the closest point of one end point to the other segment. We take the best of these candidates
// (a formulation different from Ericson's 5.1.9 clamping cascade, which the unit test implements
// independently as the oracle). Every candidate is a feasible pair of points, so the result is
// never below the true minimum, only (by rounding) above it.
SegmentClosestPoints closestPointsSegmentSegment(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1,
                                                 const Eigen::Vector3d& b0, const Eigen::Vector3d& b1)
{
  const Eigen::Vector3d u = a1 - a0;
  const Eigen::Vector3d v = b1 - b0;
  const Eigen::Vector3d d = a0 - b0;
  const double uu = u.dot(u);
  const double uv = u.dot(v);
  const double vv = v.dot(v);
  const double ud = u.dot(d);
  const double vd = v.dot(d);

  double best_s = 0.0;
  double best_t = 0.0;
  double best_sq = std::numeric_limits<double>::infinity();
  auto consider = [&](double s, double t) {
    const double sq = (d + s * u - t * v).squaredNorm();
    if (sq < best_sq)
    {
      best_sq = sq;
      best_s = s;
      best_t = t;
    }
  };

  // Interior stationary point: grad f = 0  <=>  uu s - uv t = -ud,  -uv s + vv t = vd.
  const double det = uu * vv - uv * uv;
  bool done = false;
  if (det > 0.0)
  {
    const double s_free = (uv * vd - vv * ud) / det;
    const double t_free = (uu * vd - uv * ud) / det;
    if (det > kWellConditioned * uu * vv && s_free >= 0.0 && s_free <= 1.0 && t_free >= 0.0 && t_free <= 1.0)
    {
      consider(s_free, t_free);  // exact: the unconstrained minimum is feasible
      done = true;
    }
    else
    {
      // Nearly parallel axes make the solve ill-conditioned along the valley of f, where f is
      // nearly flat, so the clamped estimate and one alternating projection from it remain good
      // candidates; with the edges below the best one is within rounding of the minimum (the
      // edges alone could miss an interior minimum by up to angle x length).
      const double s_c = clamp01(s_free);
      const double t_c = clamp01(t_free);
      consider(s_c, t_c);
      const double t_p = clamp01((vd + s_c * uv) / vv);
      const double s_p = clamp01((t_p * uv - ud) / uu);
      consider(s_p, t_p);
    }
  }
  if (!done)
  {
    // Edges s = 0, s = 1 (an end point of A against segment B) and t = 0, t = 1.
    const double t_s0 = vv > 0.0 ? clamp01(vd / vv) : 0.0;
    const double t_s1 = vv > 0.0 ? clamp01((vd + uv) / vv) : 0.0;
    const double s_t0 = uu > 0.0 ? clamp01(-ud / uu) : 0.0;
    const double s_t1 = uu > 0.0 ? clamp01((uv - ud) / uu) : 0.0;
    consider(0.0, t_s0);
    consider(1.0, t_s1);
    consider(s_t0, 0.0);
    consider(s_t1, 1.0);
  }

  SegmentClosestPoints result;
  result.s = best_s;
  result.t = best_t;
  result.point_a = a0 + best_s * u;
  result.point_b = b0 + best_t * v;
  result.distance = (result.point_b - result.point_a).norm();
  return result;
}

Eigen::Vector3d contactNormal(const Eigen::Vector3d& point_a, const Eigen::Vector3d& point_b,
                              const Eigen::Vector3d& axis_a, const Eigen::Vector3d& axis_b)
{
  const Eigen::Vector3d diff = point_b - point_a;
  const double length = diff.norm();
  if (length > kCoincidentPoints)
    return diff / length;

  // The core segments touch: the separating direction is perpendicular to both axes.
  const double la = axis_a.norm();
  const double lb = axis_b.norm();
  if (la > 0.0 && lb > 0.0)
  {
    const Eigen::Vector3d cross = (axis_a / la).cross(axis_b / lb);
    const double sine = cross.norm();
    if (sine > kParallelSine)
      return cross / sine;
  }
  // Parallel (or one segment a point): any perpendicular of the longer axis.
  if (la > 0.0 || lb > 0.0)
    return (la >= lb ? axis_a : axis_b).unitOrthogonal();
  return Eigen::Vector3d::UnitX();  // two coinciding points: every direction is as good
}

SweptLineDistance sweptLineDistance(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, double ra,
                                    const Eigen::Vector3d& b0, const Eigen::Vector3d& b1, double rb)
{
  const SegmentClosestPoints core = closestPointsSegmentSegment(a0, a1, b0, b1);
  SweptLineDistance result;
  result.normal = contactNormal(core.point_a, core.point_b, a1 - a0, b1 - b0);
  result.distance = core.distance - ra - rb;
  result.point_a = core.point_a + ra * result.normal;
  result.point_b = core.point_b - rb * result.normal;
  return result;
}

}  // namespace self_collision_avoidance

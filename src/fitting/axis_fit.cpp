// The bounding capsule along an axis, the best axis over candidates and a local search, and the
// bounding primitive of one shape (see capsule_fit.h, fitCapsuleAlongAxis and fitCapsule).
#include <self_collision_avoidance/fitting/capsule_fit.h>
#include <self_collision_avoidance/fitting/detail.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace self_collision_avoidance
{
namespace fitting_detail
{
namespace
{
// The projection of the balls along one axis, shared by every radius tried.
struct AxisProjection
{
  Vec3 axis, e1, e2;
  Eigen::Vector2d center2;  // centre of the axis line in (e1, e2)
  double min_radius = 0.0;  // max_i rho_i + w_i
  std::vector<double> t, rho, w;
  double t_min = 0.0, t_max = 0.0;
};

AxisProjection project(const Balls& balls, const Vec3& axis_in)
{
  AxisProjection pr;
  pr.axis = axis_in.normalized();
  orthonormalBasis(pr.axis, pr.e1, pr.e2);
  std::vector<Eigen::Vector2d> planar;
  planar.reserve(balls.size());
  pr.t.reserve(balls.size());
  pr.w.reserve(balls.size());
  for (const Ball& b : balls)
  {
    planar.emplace_back(b.c.dot(pr.e1), b.c.dot(pr.e2));
    pr.t.push_back(b.c.dot(pr.axis));
    pr.w.push_back(b.w);
  }
  pr.center2 = enclosingBall<2>(planar, pr.w).first;
  pr.rho.reserve(balls.size());
  double rmax = 0.0;
  for (std::size_t i = 0; i < planar.size(); ++i)
  {
    pr.rho.push_back((planar[i] - pr.center2).norm());
    rmax = std::max(rmax, pr.rho.back() + pr.w[i]);
  }
  pr.min_radius = rmax;
  pr.t_min = std::numeric_limits<double>::infinity();
  pr.t_max = -pr.t_min;
  for (std::size_t i = 0; i < pr.t.size(); ++i)
  {
    pr.t_min = std::min(pr.t_min, pr.t[i] - pr.w[i]);
    pr.t_max = std::max(pr.t_max, pr.t[i] + pr.w[i]);
  }
  return pr;
}

// The tightest end caps for radius r >= min_radius (see fitCapsuleAlongAxis): ball i is inside
// when its centre is within r - w_i of the segment.
void endCaps(const AxisProjection& pr, double r, double& t0, double& t1)
{
  t0 = std::numeric_limits<double>::infinity();
  t1 = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < pr.t.size(); ++i)
  {
    const double reach = r - pr.w[i];
    const double s = std::sqrt(std::max(0.0, reach * reach - pr.rho[i] * pr.rho[i]));
    t1 = std::max(t1, pr.t[i] - s);
    t0 = std::min(t0, pr.t[i] + s);
  }
}

double volumeAtRadius(const AxisProjection& pr, double r)
{
  double t0, t1;
  endCaps(pr, r, t0, t1);
  return capsuleVolume(r, std::max(0.0, t1 - t0));
}

Primitive capsuleAtRadius(const AxisProjection& pr, double r)
{
  double t0, t1;
  endCaps(pr, r, t0, t1);
  const Vec3 base = pr.center2.x() * pr.e1 + pr.center2.y() * pr.e2;
  if (t1 <= t0)  // every ball within reach of one point of the axis: a sphere (see the header)
    return makeSphere(base + 0.5 * (t0 + t1) * pr.axis, r);
  return makeCapsule(base + t0 * pr.axis, base + t1 * pr.axis, r);
}

// The radius at which the segment length reaches zero: t1 - t0 decreases with r, and at
// r = r_min + span (span the extent of the balls along the axis) every s_i >= span.
double sphereRadius(const AxisProjection& pr, double r_min)
{
  const double span = pr.t_max - pr.t_min;
  double lo = r_min, hi = r_min + span + kMinRadius;
  {
    double t0, t1;
    endCaps(pr, lo, t0, t1);
    if (t1 - t0 <= 0.0)
      hi = lo;
  }
  for (int it = 0; it < 60 && hi - lo > 1e-12; ++it)
  {
    const double mid = 0.5 * (lo + hi);
    double t0, t1;
    endCaps(pr, mid, t0, t1);
    (t1 - t0 > 0.0 ? lo : hi) = mid;
  }
  return hi;
}

// The radius of least volume in [a, b] by golden-section search.
double goldenSectionRadius(const AxisProjection& pr, double a, double b)
{
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = volumeAtRadius(pr, c), fd = volumeAtRadius(pr, d);
  for (int it = 0; it < 60 && b - a > 1e-10; ++it)
  {
    if (fc < fd)
    {
      b = d;
      d = c;
      fd = fc;
      c = b - g * (b - a);
      fc = volumeAtRadius(pr, c);
    }
    else
    {
      a = c;
      c = d;
      fc = fd;
      d = a + g * (b - a);
      fd = volumeAtRadius(pr, d);
    }
  }
  return 0.5 * (a + b);
}

struct RadiusVolume
{
  double radius;
  double volume;
};

// The radius of least volume in [r_min, r_sphere]. The volume need not be unimodal there: a
// coarse grid, then a golden-section search in the bracket of the best grid point.
RadiusVolume leastVolumeRadius(const AxisProjection& pr, double r_min, double r_sphere)
{
  constexpr int kGrid = 24;
  RadiusVolume best{r_min, volumeAtRadius(pr, r_min)};
  int best_k = 0;
  for (int k = 1; k <= kGrid; ++k)
  {
    const double r = r_min + (r_sphere - r_min) * k / kGrid;
    const double v = volumeAtRadius(pr, r);
    if (v < best.volume)
    {
      best = {r, v};
      best_k = k;
    }
  }
  if (r_sphere > r_min)
  {
    const double a = r_min + (r_sphere - r_min) * std::max(0, best_k - 1) / kGrid;
    const double b = r_min + (r_sphere - r_min) * std::min(kGrid, best_k + 1) / kGrid;
    const double r = goldenSectionRadius(pr, a, b);
    const double v = volumeAtRadius(pr, r);
    if (v < best.volume)
      best = {r, v};
  }
  return best;
}

// radius_search false: the smallest radius that contains the balls (the thinnest capsule, no
// side protrusion). true: the radius >= that minimising the volume.
Primitive fitAlongProjection(const AxisProjection& pr, double* volume, bool radius_search)
{
  const double r_min = std::max(pr.min_radius, kMinRadius);
  if (!radius_search)
  {
    if (volume)
      *volume = volumeAtRadius(pr, r_min);
    return capsuleAtRadius(pr, r_min);
  }
  const RadiusVolume best = leastVolumeRadius(pr, r_min, sphereRadius(pr, r_min));
  if (volume)
    *volume = best.volume;
  return capsuleAtRadius(pr, best.radius);
}

// Principal axes of a point cloud (columns, decreasing variance).
Eigen::Matrix3d pointPrincipalAxes(const Balls& balls)
{
  Vec3 mean = Vec3::Zero();
  for (const Ball& b : balls)
    mean += b.c;
  mean /= static_cast<double>(balls.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Ball& b : balls)
    cov += (b.c - mean) * (b.c - mean).transpose();
  return principalAxesOf(cov);
}

// A capsule along one axis and its volume.
struct AxisFit
{
  Vec3 axis = Vec3::UnitZ();
  double volume = std::numeric_limits<double>::infinity();
  Primitive capsule;
};

AxisFit fitOnAxis(const Balls& balls, const Vec3& axis, bool minimise_volume)
{
  AxisFit fit;
  fit.axis = axis;
  fit.capsule = fitAlongProjection(project(balls, axis), &fit.volume, minimise_volume);
  return fit;
}

// The principal axes of the centres, the hints and the frame axes, as unit vectors.
std::vector<Vec3> candidateAxes(const Balls& balls, const CapsuleFitOptions& options)
{
  std::vector<Vec3> candidates;
  auto add = [&](const Vec3& v) {
    if (v.norm() > 1e-12)
      candidates.push_back(v.normalized());
  };
  if (balls.size() >= 2)
  {
    const Eigen::Matrix3d axes = pointPrincipalAxes(balls);
    for (int k = 0; k < 3; ++k)
      add(axes.col(k));
  }
  for (const Vec3& h : options.axis_hints)
    add(h);
  add(Vec3::UnitX());
  add(Vec3::UnitY());
  add(Vec3::UnitZ());
  return candidates;
}

// Pattern search over directions: tilt the axis by `step` towards 8 directions around it, move
// where the volume drops, halve the step otherwise.
AxisFit refinedAxis(const Balls& balls, AxisFit best, const CapsuleFitOptions& options)
{
  double step = 0.2;
  for (int it = 0; it < 400 && step > options.axis_tolerance; ++it)
  {
    Vec3 e1, e2;
    orthonormalBasis(best.axis, e1, e2);
    bool improved = false;
    for (int k = 0; k < 8; ++k)
    {
      const double phi = kPi * k / 4.0;
      const Vec3 axis = (best.axis + std::tan(step) * (std::cos(phi) * e1 + std::sin(phi) * e2)).normalized();
      const AxisFit tilted = fitOnAxis(balls, axis, options.minimise_volume);
      if (tilted.volume < best.volume * (1.0 - 1e-12))
      {
        best = tilted;
        improved = true;
        break;
      }
    }
    if (!improved)
      step *= 0.5;
  }
  return best;
}
}  // namespace

Primitive capsuleAround(const Balls& balls_in, const CapsuleFitOptions& options)
{
  const Balls balls = uniqueBalls(balls_in);
  AxisFit best;
  for (const Vec3& axis : candidateAxes(balls, options))
  {
    const AxisFit fit = fitOnAxis(balls, axis, options.minimise_volume);
    if (fit.volume < best.volume)
      best = fit;
  }
  if (options.refine_axis && balls.size() >= 2)
    best = refinedAxis(balls, best, options);
  if (options.allow_sphere)
  {
    const Primitive sphere = sphereAround(balls);
    if (primitiveVolume(sphere) <= best.volume)
      best.capsule = sphere;
  }
  return oriented(ensureContains(best.capsule, balls));
}

Primitive fitPoints(const Points& points, const TriangleMesh& surface, const std::vector<Vec3>& extra_hints,
                    bool refine, bool minimise_volume)
{
  CapsuleFitOptions options;
  options.refine_axis = refine;
  options.minimise_volume = minimise_volume;
  if (!surface.triangles.empty())
  {
    const Eigen::Matrix3d axes = surfacePrincipalAxes(surface);
    for (int k = 0; k < 3; ++k)
      options.axis_hints.push_back(axes.col(k));
  }
  for (const Vec3& h : extra_hints)
    options.axis_hints.push_back(h);
  return fitCapsule(points, options);
}
}  // namespace fitting_detail

using namespace fitting_detail;

Primitive fitCapsuleAlongAxis(const std::vector<Eigen::Vector3d>& points_in, const Eigen::Vector3d& axis,
                              bool minimise_volume)
{
  if (points_in.empty())
    throw std::invalid_argument("fitCapsuleAlongAxis: no points");
  if (!(axis.norm() > 0.0))
    throw std::invalid_argument("fitCapsuleAlongAxis: zero axis");
  const Balls balls = uniqueBalls(pointBalls(points_in));
  const Primitive p = fitAlongProjection(project(balls, axis), nullptr, minimise_volume);
  return oriented(ensureContains(p, balls));
}

Primitive fitCapsule(const std::vector<Eigen::Vector3d>& points, const CapsuleFitOptions& options)
{
  if (points.empty())
    throw std::invalid_argument("fitCapsule: no points");
  return capsuleAround(pointBalls(points), options);
}

Primitive fitCapsuleAroundPrimitives(const std::vector<Primitive>& primitives, const CapsuleFitOptions& options)
{
  if (primitives.empty())
    throw std::invalid_argument("fitCapsuleAroundPrimitives: no primitives");
  Balls balls;
  for (const Primitive& p : primitives)
  {
    const Balls b = primitiveBalls(p);
    balls.insert(balls.end(), b.begin(), b.end());
  }
  return capsuleAround(balls, options);
}

Primitive primitiveFromShape(const Shape& shape, int resolution, bool minimise_volume)
{
  switch (shape.type)
  {
    case ShapeType::Sphere:
      return makeSphere(shape.pose.translation(), shape.radius);
    case ShapeType::Cylinder:
    {
      // The capsule on the cylinder's axis between its end-face centres, with its radius: the
      // thinnest capsule that contains it (the rims are at distance r from the axis).
      const Vec3 half = shape.pose.linear() * Vec3(0, 0, 0.5 * shape.length);
      return oriented(makeCapsule(shape.pose.translation() - half, shape.pose.translation() + half, shape.radius));
    }
    case ShapeType::Box:
    {
      int longest = 0;
      shape.size.maxCoeff(&longest);
      return fitCapsuleAlongAxis(shapeHullPoints(shape, resolution), shape.pose.linear().col(longest), minimise_volume);
    }
    case ShapeType::Mesh:
    {
      const TriangleMesh surface = shapeSurface(shape, resolution);
      return fitPoints(surface.vertices, surface, {}, true, minimise_volume);
    }
  }
  throw std::invalid_argument("primitiveFromShape: unknown shape type");
}

}  // namespace self_collision_avoidance
